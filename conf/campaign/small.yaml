# A small campaign for tests and smoke runs: configs 2 and 3, cold, one repetition, a short
# run (10 s steady), every file kind (ICP, Dysinet, IFM, hammer), IFM shortened to 8 s.
defaults:
  - default
  - _self_

name: small
configs_to_write: [2, 3]
conditions: [cold]
repetitions: 1
workers: 1
drive:
  t_pre: 1.0
  t_up: 3.0
  t_steady: 6.0
  t_post: 1.0
  max_duration: 30.0
  t_down: {resatec: 8.0, coil: 10.0, rubber: 9.0}
  pendulum_hz: 1.2
  coulomb: 1.5
ifm:
  configs: [2, 3]
  duration_s: 8.0
  anomalies: [[4.0, 0.4, 1.0104, 1.6]]   # one Appendix-M-like event inside the short stream
hammer:
  duration_s: 8.0
  impacts: 3
