# Table 22.  h is the RK4 step the thesis used (1/1200 s).
rpm_op: 960.0
t_stat: 5.0
t_up: 4.0
t_down: 30.0
duration: 110.0
coastdown: linear       # linear (thesis model) | exponential (as measured, Section 2.4.2)
rpm_end: 30.0           # rpm at the end of an exponential coast-down
h: 0.00083333333333333
