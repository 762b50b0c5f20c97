# Held-out vehicle of the verdict benchmark (never in a test fixture or a packaged rule set):
# a heavier car body on a softer primary suspension, with stiffer dampers than the paper car.
extends: paper_man.yaml
name: Benchmark heavy car, soft primary
carbody:
  mass_kg: 28500.0
  pitch_inertia_kg_m2: 985000.0
bogie:
  mass_kg: 6900.0
primary:
  stiffness_n_per_m: 4.0e6
  damping_n_s_per_m: 6.0e3
secondary:
  air_spring_stiffness_n_per_m: 640000.0
  damper_damping_n_s_per_m: 21000.0
  damper_series_stiffness_n_per_m: 125000.0
