fdd: 1
kind: des
name: valve
description: >-
  A valve that can stick closed, a minimal crisp plant for diagnosability (the textbook shape of
  Sampath et al.): the fault 'stick' is unobservable, and a stuck valve answers an 'open' command
  with 'no_flow' instead of 'flow', so the fault is diagnosable: at most two observable events
  after it, the diagnoser is sure.
places: [closed, open, stuck, stuck_cmd]
events:
  - {name: open_cmd}
  - {name: flow}
  - {name: no_flow}
  - {name: stick, observable: false, fault: true}
initial: closed
transitions:
  - {from: closed, to: open, event: open_cmd}
  - {from: open, to: closed, event: flow}
  - {from: closed, to: stuck, event: stick}
  - {from: stuck, to: stuck_cmd, event: open_cmd}
  - {from: stuck_cmd, to: stuck, event: no_flow}
