fdd: 1
kind: plant
name: gas_ring
type: network
description: >
  A small town's gas distribution ring, not the thesis' network: two city
  gate stations s1 and s2 feed a ring of 4-inch mains past two districts c1
  and c2 (pipes a: s1-c1, b: c1-c2, c: c2-s2, d: s2-s1). The same Weymouth
  law and fault model as section 3.6 (a leak node in the middle of every
  pipe); two of the mains, b and c, may leak. The sensors are noisy (0.05 psi,
  50 SCF/h), so the structural residuals' thresholds come from the noise.
network:
  units: q SCF/h, P psia, L mi, d in, T degR, f Darcy
  coefficient: 3.22
  base_temperature: 520
  base_pressure: 14.73
  gas_gravity: 0.6
  temperature: 520
  compressibility: 0.9
  friction: 0.015
  nodes:
    s1: {pressure: 100, description: city gate 1}
    s2: {pressure: 99, description: city gate 2}
    c1: {demand: 20000, description: district 1}
    c2: {demand: 30000, description: district 2}
  pipes:
    a: {from: s1, to: c1, length: 2, diameter: 4}
    b: {from: c1, to: c2, length: 1.5, diameter: 4}
    c: {from: s2, to: c2, length: 2.5, diameter: 4}
    d: {from: s2, to: s1, length: 3, diameter: 3}
faults:
  leak_b: {kind: leak, pipe: b, bounds: [0, 100], description: leak in main b}
  leak_c: {kind: leak, pipe: c, bounds: [0, 100], description: leak in main c}
duration: 40
dt: 1
scenarios:
  nominal:
    description: no leak, noisy sensors
    noise: &noise {outputs: {P_s1: 0.05, P_s2: 0.05, P_c1: 0.05, P_c2: 0.05, qin_a: 50, qout_a: 50, qin_b: 50,
                             qout_b: 50, qin_c: 50, qout_c: 50, qin_d: 50, qout_d: 50, Qs_s1: 50, Qs_s2: 50}}
  leak_b:
    description: 10 % leak in main b from 20 s
    faults: {leak_b: {value: 10, start: 20}}
    noise: *noise
  leak_c:
    description: 8 % leak in main c from 20 s
    faults: {leak_c: {value: 8, start: 20}}
    noise: *noise
  both:
    description: leaks in b (10 %) and c (8 %) from 20 s
    faults: {leak_b: {value: 10, start: 20}, leak_c: {value: 8, start: 20}}
    noise: *noise
