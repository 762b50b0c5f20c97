# Rules calibrated by damper-report 0.1.0 calibrate on 2026-12-15 from vehicle
# (samples/vehicle.yaml). Units: frequency Hz, damping %,
# ratio = leading/trailing car-body amplitude; ε is a fraction of the nominal ε10.
# Every model's r is √R² of ε; models with |r| < 0.96 are left out;
# those steady across ε become `expect` entries (value, its scatter and the paper
# method's tolerance). Each model's `scatter` is the std of the runs about it beyond
# their identification σ; decision.method likelihood combines them (see the README):
#   zeta1 bounce damping: |R| 0.684 < 0.96: left out; not steady (state means std 0.891 > runs std 0.347): no expectation
#   zeta1 bounce ratio: |R| 0.178 < 0.96: left out; steady: expect 0.9933 ± 0.071
#   zeta1 pitch damping: |R| 0.087 < 0.96: left out; not steady (state means std 0.739 > runs std 0.327): no expectation
#   zeta1 pitch ratio: |R| 0.108 < 0.96: left out; steady: expect 1.001 ± 0.025
#   zeta2 bounce damping: |R| 0.485 < 0.96: left out; not steady (state means std 0.54 > runs std 0.323): no expectation
#   zeta2 pitch damping: |R| 0.266 < 0.96: left out; not steady (state means std 0.508 > runs std 0.318): no expectation
#   zeta3 bounce damping: |R| 0.515 < 0.96: left out; not steady (state means std 0.516 > runs std 0.331): no expectation
#   zeta3 bounce ratio: no usable trend; kept because another hypothesis uses this parameter: expect its mean 0.9175 ± 0.22 (the spread of its runs)
#   zeta3 pitch damping: |R| 0.270 < 0.96: left out; not steady (state means std 0.43 > runs std 0.379): no expectation
extends: default.yaml
schema: 1
name: sample-vehicle
description: Calibrated for MAN end car (paper_freq) by the virtual test of the seed paper (regenerate
  with damper-report calibrate).
vehicle: MAN end car (paper_freq)
vehicles:
- MAN end car (paper_freq)
- MAN-A

hypotheses:
  zeta1:
    description: all four secondary vertical dampers
    dampers: [1, 2, 3, 4]
    models:
    - {mode: bounce, parameter: frequency, form: linear, a: 9.574465442, b: -13.98442543, r: 0.9888, scatter: 0.00188}
    - mode: pitch
      parameter: frequency
      form: polynomial
      coefficients: [158.6266508, -151.0719856, 35.99899832]
      domain: [2.098280406, 2.386253504]
      r: 0.9899
      scatter: 0.00544
    expect:
    - {mode: bounce, parameter: ratio, value: 0.9933, tolerance: 0.071, scatter: 0.00718}
    - {mode: pitch, parameter: ratio, value: 1.0014, tolerance: 0.025, scatter: 0.00302}
  zeta2:
    description: the two leading dampers δ1, δ2
    dampers: [1, 2]
    models:
    - {mode: bounce, parameter: frequency, form: linear, a: 18.0064611, b: -27.14331431, r: 0.9695, scatter: 0.00398}
    - mode: bounce
      parameter: ratio
      form: polynomial
      coefficients: [10.36072345, -14.8137761, 5.316070776]
      domain: [0.6918789288, 1.393301248]
      r: 0.9634
      scatter: 0.0209
    - mode: pitch
      parameter: frequency
      form: polynomial
      coefficients: [356.3912831, -333.2851738, 77.90670361]
      domain: [2.139001898, 2.317062988]
      r: 0.9789
      scatter: 0.00354
    - {mode: pitch, parameter: ratio, form: exponential, a: 1.43538415e-08, b: 18.05199493, r: 0.9913,
      scatter: 0.00619}
    expect: []
  zeta3:
    description: the two trailing dampers δ3, δ4
    dampers: [3, 4]
    models:
    - mode: bounce
      parameter: frequency
      form: polynomial
      coefficients: [488.2316403, -653.3370196, 218.6052185]
      domain: [1.494330794, 1.603069369]
      r: 0.9828
      scatter: 0.0053
    - mode: pitch
      parameter: frequency
      form: polynomial
      coefficients: [464.7339451, -430.6377744, 99.77489359]
      domain: [2.158046774, 2.311584353]
      r: 0.964
      scatter: 0.00516
    - {mode: pitch, parameter: ratio, form: exponential, a: 21601410.15, b: -16.9062335, r: 0.9955, scatter: 0.00332}
    expect:
    - {mode: bounce, parameter: ratio, value: 0.9175, tolerance: 0.22, scatter: 0.0658}

decision:
  method: likelihood

provenance:
  tool: damper-report 0.1.0 calibrate
  date: '2026-12-15'
  source: vehicle
  inputs: [samples/vehicle.yaml]
  inputs_sha256: [4a0fd620c0bec764d60e76d6b3626a7958d7e0fa72713b970e129156827f26fa]
  speed_kmh: null
  speeds_kmh: [70.0, 80.0, 90.0]
  track: erri_low
  seeds: [1, 2, 3]
  minutes: 10.0
  epsilons: [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0]
  min_r: 0.96
  fits:
  - {hypothesis: zeta1, mode: bounce, parameter: frequency, form: linear, r: 0.9888, n: 30, used: true,
    note: '', rms_epsilon: 0.0757, scatter: 0.00188, id_sigma: 0.00729, expect: null}
  - {hypothesis: zeta1, mode: bounce, parameter: damping, form: linear, r: 0.6839, n: 30, used: false,
    note: '|R| 0.684 < 0.96: left out; not steady (state means std 0.891 > runs std 0.347): no expectation',
    rms_epsilon: 0.2196, scatter: 0.764, id_sigma: 0.782, expect: null}
  - hypothesis: zeta1
    mode: bounce
    parameter: ratio
    form: linear
    r: 0.1784
    n: 30
    used: false
    note: '|R| 0.178 < 0.96: left out; steady: expect 0.9933 ± 0.071'
    rms_epsilon: 0.2904
    scatter: 0.0819
    id_sigma: 0.0393
    expect: {mode: bounce, parameter: ratio, value: 0.9933, tolerance: 0.071, scatter: 0.00718}
  - {hypothesis: zeta1, mode: pitch, parameter: frequency, form: polynomial, r: 0.9899, n: 23, used: true,
    note: '', rms_epsilon: 0.0526, scatter: 0.00544, id_sigma: 0.00834, expect: null}
  - {hypothesis: zeta1, mode: pitch, parameter: damping, form: linear, r: 0.0874, n: 23, used: false,
    note: '|R| 0.087 < 0.96: left out; not steady (state means std 0.739 > runs std 0.327): no expectation',
    rms_epsilon: 0.2997, scatter: 9.12, id_sigma: 0.574, expect: null}
  - hypothesis: zeta1
    mode: pitch
    parameter: ratio
    form: linear
    r: 0.1075
    n: 23
    used: false
    note: '|R| 0.108 < 0.96: left out; steady: expect 1.001 ± 0.025'
    rms_epsilon: 0.2984
    scatter: 0.044
    id_sigma: 0.0145
    expect: {mode: pitch, parameter: ratio, value: 1.0014, tolerance: 0.025, scatter: 0.00302}
  - {hypothesis: zeta2, mode: bounce, parameter: frequency, form: linear, r: 0.9695, n: 30, used: true,
    note: '', rms_epsilon: 0.1397, scatter: 0.00398, id_sigma: 0.00921, expect: null}
  - {hypothesis: zeta2, mode: bounce, parameter: damping, form: linear, r: 0.4853, n: 30, used: false,
    note: '|R| 0.485 < 0.96: left out; not steady (state means std 0.54 > runs std 0.323): no expectation',
    rms_epsilon: 0.2612, scatter: 0.859, id_sigma: 0.577, expect: null}
  - {hypothesis: zeta2, mode: bounce, parameter: ratio, form: polynomial, r: 0.9634, n: 30, used: true,
    note: '', rms_epsilon: 0.106, scatter: 0.0209, id_sigma: 0.0361, expect: null}
  - {hypothesis: zeta2, mode: pitch, parameter: frequency, form: polynomial, r: 0.9789, n: 20, used: true,
    note: '', rms_epsilon: 0.0853, scatter: 0.00354, id_sigma: 0.00915, expect: null}
  - {hypothesis: zeta2, mode: pitch, parameter: damping, form: linear, r: 0.2658, n: 20, used: false,
    note: '|R| 0.266 < 0.96: left out; not steady (state means std 0.508 > runs std 0.318): no expectation',
    rms_epsilon: 0.2792, scatter: 1.91, id_sigma: 0.399, expect: null}
  - {hypothesis: zeta2, mode: pitch, parameter: ratio, form: exponential, r: 0.9913, n: 20, used: true,
    note: '', rms_epsilon: 0.0542, scatter: 0.00619, id_sigma: 0.00967, expect: null}
  - {hypothesis: zeta3, mode: bounce, parameter: frequency, form: polynomial, r: 0.9828, n: 30, used: true,
    note: '', rms_epsilon: 0.1497, scatter: 0.0053, id_sigma: 0.00728, expect: null}
  - {hypothesis: zeta3, mode: bounce, parameter: damping, form: linear, r: 0.5153, n: 30, used: false,
    note: '|R| 0.515 < 0.96: left out; not steady (state means std 0.516 > runs std 0.331): no expectation',
    rms_epsilon: 0.2594, scatter: 0.718, id_sigma: 0.57, expect: null}
  - hypothesis: zeta3
    mode: bounce
    parameter: ratio
    form: linear
    r: 0.9598
    n: 30
    used: false
    note: 'no usable trend; kept because another hypothesis uses this parameter: expect its mean 0.9175
      ± 0.22 (the spread of its runs)'
    rms_epsilon: 0.1268
    scatter: 0.0138
    id_sigma: 0.0397
    expect: {mode: bounce, parameter: ratio, value: 0.9175, tolerance: 0.22, scatter: 0.0658}
  - {hypothesis: zeta3, mode: pitch, parameter: frequency, form: polynomial, r: 0.964, n: 20, used: true,
    note: '', rms_epsilon: 0.1175, scatter: 0.00516, id_sigma: 0.00853, expect: null}
  - {hypothesis: zeta3, mode: pitch, parameter: damping, form: linear, r: 0.2703, n: 20, used: false,
    note: '|R| 0.270 < 0.96: left out; not steady (state means std 0.43 > runs std 0.379): no expectation',
    rms_epsilon: 0.2812, scatter: 1.58, id_sigma: 0.57, expect: null}
  - {hypothesis: zeta3, mode: pitch, parameter: ratio, form: exponential, r: 0.9955, n: 20, used: true,
    note: '', rms_epsilon: 0.0472, scatter: 0.00332, id_sigma: 0.0105, expect: null}
