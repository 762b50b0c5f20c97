# Preset `monotone` of the railway-domain note (section 1.4): the paper's car with a damper
# whose every eigen-trend stays monotonic in ε (smaller frequency shift than `paper_freq`).
# Solved so that the nominal bounce damping is 3.45 % (paper Table 2, ε10) and the pitch
# damping just reaches its maximum at ε = 1 (equal at ε = 0.9 and 1.0).
# Reference: nominal bounce 1.5057 Hz / 3.45 %, pitch 2.1791 Hz / 3.63 %.
extends: paper_man.yaml
name: MAN end car (monotone)
secondary:
  damper_damping_n_s_per_m: 5881.64
  damper_series_stiffness_n_per_m: 82010.42
