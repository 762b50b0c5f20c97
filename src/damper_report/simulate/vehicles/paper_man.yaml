# Vertical model of the Medellín metro MAN end car (seed paper, Appendix 3), preset
# `paper_freq` of the project's railway-domain note (section 1.3-1.4).
# SI units, named in every key. Per-element values: an air spring, damper and axle box each
# stand for one of the two (left and right) of a bogie or wheelset.
# Damper states ε multiply `secondary.damper_damping_n_s_per_m` (ε = 1 nominal, 0 removed).
#
# Reference eigenvalues (car-body modes, |λ|/2π and −Re λ/|λ|):
#   dampers removed (ε = 0): bounce 1.4700 Hz, pitch 2.1000 Hz   (paper Table 1, EMA)
#   nominal (ε = 1):         bounce 1.5610 Hz / 3.45 %            (paper Table 2, ε10)
#                            pitch  2.2487 Hz / 2.71 %            (predicted; paper: 2.195 / 2.27)

name: MAN end car (paper_freq)

# ET420 end car bogie pivot distance 16.5 m (public ET420 data; the paper gives none).
half_bogie_distance_m: 8.25

carbody:
  mass_kg: 24486.36              # paper Table A3
  # Solved so that the undamped pitch is 2.10 Hz (Table 1) with l = 8.25 m: radius of
  # gyration 5.77 m, 85 % of a uniform 23.3 m box.
  pitch_inertia_kg_m2: 816464.4
  length_m: 23.3                 # ET420 end car; used only by the bending mode shape
  # First vertical bending mode, off by default (domain note: 10 Hz, 2 % when wanted):
  #   bending: {frequency_hz: 10.0, damping_ratio: 0.02}
  bending: null

bogie:
  # Paper Table A3 (bogie frame, read as the sprung bogie mass including the motor share).
  mass_kg: 6102.44
  pitch_inertia_kg_m2: 4000.0    # assumed, about mass × (0.8 m)²; affects only bogie pitch
  half_wheelbase_m: 1.25         # ET420 wheelbase 2.5 m

wheelset:
  mass_kg: 1770.88               # paper Table A3: 7083.52 kg for the 4 axle-wheel sets
  # Rigid wheelsets follow the track. A contact/track spring per wheelset instead:
  #   contact: {stiffness_n_per_m: 2.0e8, damping_n_s_per_m: 2.0e5}
  contact: null

primary:
  # Paper "linear 1.00 kN/mm" and "shear k_z 12.16 kN/mm" read as parallel: 13.16 kN/mm.
  stiffness_n_per_m: 1.316e7
  damping_n_s_per_m: 1.0e4       # assumed rubber hysteresis equivalent

secondary:
  # Effective air spring, solved so that the undamped bounce is 1.47 Hz (Table 1). The
  # paper's 4.52 kN/mm is the auxiliary rubber stack (it would give 4.3 Hz).
  air_spring_stiffness_n_per_m: 532904.9
  air_spring_damping_n_s_per_m: 0.0    # no orifice damping, as in the paper's model
  # Damper c_d and its series (end) stiffness k_d, solved so that the nominal bounce is
  # 1.561 Hz / 3.45 % (paper Table 2, ε10). k_d is far softer than real end bushes.
  damper_damping_n_s_per_m: 15461.03
  damper_series_stiffness_n_per_m: 92521.08
