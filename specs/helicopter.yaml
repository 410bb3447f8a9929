fdd: 1
kind: plant
name: helicopter
type: state_space
description: >
  Linear 9-state, 5-input hover model of a small helicopter (thesis section 6.3,
  eq 6-2) with states x = [u v w p q r phi theta psi] (body velocities ft/s,
  body rates rad/s, attitudes rad) and inputs [lat lon col ped tail] (lateral
  cyclic, longitudinal cyclic, main-rotor collective, pedal = tail-rotor
  collective, horizontal-tail incidence). The thesis' matrices are not in its
  text, so this spec is built from the Westland Lynx hover model published with
  Skogestad & Postlethwaite (8 states, 4 inputs), reordered to the thesis'
  states and inputs, with the heading equation psi' = -0.05348 q + r (the
  book's heading-rate output row) added, and a zero column for the tail
  incidence: a fault on that input therefore has no effect and is undetectable.
  The Lynx inputs are blade angles (rad), not the thesis' stick inches. The
  open-loop model is unstable (a slow oscillatory mode at 0.23 +/- 0.55j), so
  runs are short, as in the thesis (faults at 0.02 s, 1 s windows).
  Sensors: u v w p q r (outputs y_u ... y_r).
  Parameter faults scale groups of entries by (1 - value) (eq 1-10; 0-based
  [row, column] indices into A and B below): 1 fuselage - force derivatives due
  to velocity (X_u ... Z_w); 2 wing/fin - roll and yaw moments due to u and w;
  3 main rotor - the cyclic and collective control columns and the roll/pitch
  rate damping and coupling (L_p, L_q, M_p, M_q); 4 tail rotor - the pedal
  column, N_v and N_r; 5 horizontal tail - pitch moment due to u and w (M_u, M_w).
source: >
  S. Skogestad and I. Postlethwaite, Multivariable Feedback Control: Analysis and
  Design, 2nd ed., Wiley 2005, section 13.2 (Westland Lynx hover model), matrices
  as distributed with the book's MATLAB files and in GNU Octave's control package
  (gnu-octave/pkg-control, inst/WestlandLynx.m). Reordering: thesis state i is
  book state [v_x v_y v_z p q xi phi theta][i]; thesis inputs [lat lon col ped]
  are book inputs [3 2 1 4].
states:
  u: {unit: ft/s}
  v: {unit: ft/s}
  w: {unit: ft/s}
  p: {unit: rad/s}
  q: {unit: rad/s}
  r: {unit: rad/s}
  phi: {unit: rad}
  theta: {unit: rad}
  psi: {unit: rad}
inputs:
  lat: {unit: rad, description: lateral cyclic}
  lon: {unit: rad, description: longitudinal cyclic}
  col: {unit: rad, description: main-rotor collective}
  ped: {unit: rad, description: pedal (tail-rotor collective)}
  tail: {unit: deg, description: horizontal-tail incidence (no effect in this model)}
outputs:
  y_u: {unit: ft/s, nominal: 0.03}
  y_v: {unit: ft/s, nominal: 0.03}
  y_w: {unit: ft/s, nominal: 0.03}
  y_p: {unit: rad/s, nominal: 0.003}
  y_q: {unit: rad/s, nominal: 0.003}
  y_r: {unit: rad/s, nominal: 0.003}
matrices:
  A:
      - [-0.0212158113718, -0.02116791903973, 0.01581159234047, -0.50335502624512, 2.2978591918945, 0, 0, -32.103607177734, 0]
      - [0.02122657001019, -0.0378797352314, 0.00035400385968, -2.3472175598145, -0.50361156463623, 0.83494758605957, 32.057830810547, 0.10216116905212, 0]
      - [0.01398963481188, -0.00090675335377, -0.29051351547241, -0.00400543212891, -0.05741119384766, 0, 1.7138290405273, -1.9109725952148, 0]
      - [0.10678052902222, -0.09491866827011, 0.00710757449269, -11.570495605469, -2.5446376800537, -0.0636026263237, 0, 0, 0]
      - [0.01665188372135, 0.01846204698086, -0.00118747074157, 0.43935656547546, -1.9981822967529, 0, 0, 0, 0]
      - [0.01925575733185, -0.00459562242031, 0.00212036073208, -2.0408954620361, -0.4589991569519, -0.73502779006958, 0, 0, 0]
      - [0, 0, 0, 1, -0.0031822193414, 0.0595246553421, 0, 0, 0]
      - [0, 0, 0, 0, 0.99857378005981, 0.05338427424431, 0, 0, 0]
      - [0, 0, 0, 0, -0.05348, 1, 0, 0, 0]
  B:
      - [-0.01637935638428, -0.54450607299805, 0.28773546218872, 0, 0]
      - [-0.54453611373901, 0.01636743545532, -0.01907348632812, 0.23484230041504, 0]
      - [0, -0.00038146972656, -4.8206329345703, 0, 0]
      - [-2.752477645874, 0.08278584480286, 0.12433505058289, -0.01788876950741, 0]
      - [0.01429074257612, 0.47509527206421, -0.03635892271996, 0, 0]
      - [-0.49651837348938, 0.01495801657438, 0.30449151992798, -0.20674192905426, 0]
      - [0, 0, 0, 0, 0]
      - [0, 0, 0, 0, 0]
      - [0, 0, 0, 0, 0]
  C:
    - [1, 0, 0, 0, 0, 0, 0, 0, 0]
    - [0, 1, 0, 0, 0, 0, 0, 0, 0]
    - [0, 0, 1, 0, 0, 0, 0, 0, 0]
    - [0, 0, 0, 1, 0, 0, 0, 0, 0]
    - [0, 0, 0, 0, 1, 0, 0, 0, 0]
    - [0, 0, 0, 0, 0, 1, 0, 0, 0]
faults:
  param1:
    kind: parameter
    description: fuselage - force derivatives due to velocity
    entries: {A: [[0, 0], [0, 1], [0, 2], [1, 0], [1, 1], [1, 2], [2, 0], [2, 1], [2, 2]]}
  param2:
    kind: parameter
    description: wing/fin - roll and yaw moments due to u and w
    entries: {A: [[3, 0], [3, 1], [3, 2], [5, 0], [5, 2]]}
  param3:
    kind: parameter
    description: main rotor - cyclic and collective control derivatives, roll/pitch rate damping
    entries:
      A: [[3, 3], [3, 4], [4, 3], [4, 4]]
      B: [[0, 0], [1, 0], [2, 0], [3, 0], [4, 0], [5, 0], [0, 1], [1, 1], [2, 1], [3, 1], [4, 1], [5, 1], [0, 2], [1, 2], [2, 2], [3, 2], [4, 2], [5, 2]]
  param4:
    kind: parameter
    description: tail rotor - pedal control derivatives, N_v and N_r
    entries:
      A: [[5, 1], [5, 5]]
      B: [[0, 3], [1, 3], [2, 3], [3, 3], [4, 3], [5, 3]]
  param5:
    kind: parameter
    description: horizontal tail - pitch moment due to u and w
    entries: {A: [[4, 0], [4, 2]]}
  act1: {kind: actuator, input: lat, description: percentage loss of the lateral cyclic actuator}
  act2: {kind: actuator, input: lon, description: percentage loss of the longitudinal cyclic actuator}
  act3: {kind: actuator, input: col, description: percentage loss of the collective actuator}
  act4: {kind: actuator, input: ped, description: percentage loss of the pedal actuator}
  stuck1: {kind: stuck, input: lat, description: lateral cyclic actuator stuck at its value at the fault time}
  stuck2: {kind: stuck, input: lon, description: longitudinal cyclic actuator stuck at its value at the fault time}
  stuck3: {kind: stuck, input: col, description: collective actuator stuck at its value at the fault time}
  stuck4: {kind: stuck, input: ped, description: pedal actuator stuck at its value at the fault time}
  tail_incidence: {kind: actuator, input: tail, description: "tail-incidence actuator loss, undetectable (zero column of B)"}
solver: {method: RK45, rtol: 1.0e-8, atol: 1.0e-10}
duration: 1
dt: 0.002
scenarios:
  nominal:
    description: hover with small sinusoidal stick excitation on the four control inputs, no fault
    inputs: &excitation
      lat: {sine: {amplitude: 0.01, frequency: 1.1}}
      lon: {sine: {amplitude: 0.01, frequency: 0.7}}
      col: {sine: {amplitude: 0.01, frequency: 0.5}}
      ped: {sine: {amplitude: 0.01, frequency: 1.3}}
      tail: {sine: {amplitude: 0.5, frequency: 0.9}}
  abrupt_rotor:
    description: 6.3.3 first scenario - 50 % abrupt faults in parameters 3 and 4 at 0.02 s
    inputs: *excitation
    faults:
      param3: {value: 0.5, start: 0.02}
      param4: {value: 0.5, start: 0.02}
  incipient_rotor:
    description: 6.3.3 second scenario - 50 %, 50 % and 20 % incipient faults in parameters 3, 4, 5 from 0.02 s (ramps over 0.5 s)
    inputs: *excitation
    faults:
      param3: {value: 0.5, profile: incipient, start: 0.02, end: 0.52}
      param4: {value: 0.5, profile: incipient, start: 0.02, end: 0.52}
      param5: {value: 0.2, profile: incipient, start: 0.02, end: 0.52}
  abrupt_rotor_stuck:
    description: >-
      6.3.3 third scenario - 50 % abrupt faults in parameters 3 and 4 and a stuck actuator 1 at 0.02 s.
      The thesis calls it a "50 % stuck fault" and defines it as "actuator begins to work normally, at
      the instant t, it sticks and remains at working condition of time t", and Appendix A's stuck
      labels are binary (no stuck / stuck), so the actuator holds its value (stuck1 = 1). fdd's earlier
      reading, a half blend u + 0.5 (u(t0) - u), differs from a 50 % loss of act1 by a constant 0.0007
      rad and is diagnosed as act1 (docs/diagnose.md).
    inputs: *excitation
    faults:
      param3: {value: 0.5, start: 0.02}
      param4: {value: 0.5, start: 0.02}
      stuck1: {value: 1, start: 0.02}
  actuator_loss:
    description: 30 % loss of the longitudinal cyclic actuator at 0.02 s
    inputs: *excitation
    faults:
      act2: {value: 0.3, start: 0.02}
