fdd: 1
kind: plant
name: example_5_2
type: ode
description: >
  Thesis Example 5.2 (section 5.2.2): x1' = x2 + u, x2' = -x2 - x1 + fc, y = x1 + u. The thesis calls
  it not diagnosable (fc = x2' + x2 + y - u) but observable if fc equals zero (x1 = y - u,
  x2 = y' - u' - u). 'fdd plant check' gives the observability rank and the fault's relative degree.
source: thesis Example 5.2 (the OCR drops the derivative dots; restored from the text)
states:
  x1: {initial: 0}
  x2: {initial: 0}
inputs:
  u: {nominal: 0}
equations:
  x1: x2 + u
  x2: -x2 - x1 + fc
outputs:
  y: {expr: x1 + u, nominal: 1}
faults:
  fc: {kind: component, nominal: 1, description: the additive fault of Example 5.2}
duration: 1
dt: 0.01
scenarios:
  nominal: {description: fault-free}
