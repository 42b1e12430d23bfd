# Table 2.
rpm_op: 985.0
t_stat: 5.0
t_up: 3.0
t_down: 120.0
duration: 200.0
coastdown: linear
rpm_end: 30.0
h: 0.001
