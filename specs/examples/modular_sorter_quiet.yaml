fdd: 1
kind: des
name: sorter_quiet
description: >
  A sorter like modular_sorter.yaml whose misrouted parts leave as sorted ones do ('sort'):
  nothing it observes tells a misroute apart.
places: [wait, got, bad]
events:
  - pass
  - sort
  - {name: misroute, observable: false, fault: true}
initial: wait
transitions:
  - {from: wait, to: got, event: pass}
  - {from: got, to: wait, event: sort}
  - {from: got, to: bad, event: misroute}
  - {from: bad, to: wait, event: sort}
