# Held-out vehicle of the verdict benchmark (never in a test fixture or a packaged rule set):
# a lighter car body with its first vertical bending mode (10 Hz), a lighter bogie on a stiffer
# primary, and the weaker dampers of the `monotone` preset (smaller frequency shifts with ε).
extends: monotone.yaml
name: Benchmark light car, bending on
carbody:
  mass_kg: 21500.0
  pitch_inertia_kg_m2: 700000.0
  bending: {frequency_hz: 10.0, damping_ratio: 0.02}
bogie:
  mass_kg: 5200.0
primary:
  stiffness_n_per_m: 2.0e7
secondary:
  air_spring_stiffness_n_per_m: 480000.0
