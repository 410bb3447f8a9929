fdd: 1
kind: des
name: sorter
description: >
  The sorter behind modular_belt.yaml: it takes each part the belt passes and sorts it. A
  misrouted part is rejected ('reject', which a sorted part never shows).
places: [wait, got, bad]
events:
  - pass
  - sort
  - reject
  - {name: misroute, observable: false, fault: true}
initial: wait
transitions:
  - {from: wait, to: got, event: pass}
  - {from: got, to: wait, event: sort}
  - {from: got, to: bad, event: misroute}
  - {from: bad, to: wait, event: reject}
