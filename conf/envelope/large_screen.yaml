# Table 4.
rpm_op: 750.0
t_stat: 17.0
t_up: 5.0
t_down: 40.0
duration: 302.0
coastdown: linear
rpm_end: 30.0
h: 0.001953125
