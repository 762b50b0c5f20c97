# Preset `paper_fit` of the railway-domain note (section 1.4): soft primary (the paper's
# "linear 1.00 kN/mm" alone) and a least-squares fit of air spring, pitch inertia, damper and
# primary damping to the paper's undamped 1.47 / 2.10 Hz (Table 1, held exactly) and its 8
# numbers f, ζ of bounce and pitch at ε = 0.1 and 1.0 (Table 2, hypothesis ζ1).
# Reference: nominal 1.550 Hz / 3.21 %, 2.212 Hz / 2.33 %; ε = 0.1: 1.4726 Hz / 1.26 %,
# 2.1063 Hz / 1.62 %. Largest residual 0.8 % in f or 0.54 points in ζ.
extends: paper_man.yaml
name: MAN end car (paper_fit)
carbody:
  pitch_inertia_kg_m2: 773946.0
primary:
  stiffness_n_per_m: 1.0e6
  damping_n_s_per_m: 834.3
secondary:
  air_spring_stiffness_n_per_m: 746335.0
  damper_damping_n_s_per_m: 27899.9
  damper_series_stiffness_n_per_m: 180290.4
