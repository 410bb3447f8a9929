fdd: 1
kind: plant
name: example_5_1
type: ode
description: >
  Thesis Example 5.1 (section 5.2.2): x1' = x1 + u + fc, x2' = -x2 + x1, y = x1. The thesis calls it
  diagnosable (fc = y' - y - u) but not observable (x2 is not observable with respect to u and y).
  'fdd plant check' gives the observability rank and the fault's relative degree.
source: thesis Example 5.1 (the OCR drops the derivative dots; restored from the text)
states:
  x1: {initial: 0}
  x2: {initial: 0}
inputs:
  u: {nominal: 0}
equations:
  x1: x1 + u + fc
  x2: -x2 + x1
outputs:
  y: {expr: x1, nominal: 1}
faults:
  fc: {kind: component, nominal: 1, description: the additive fault of Example 5.1}
duration: 1
dt: 0.01
scenarios:
  nominal: {description: fault-free}
