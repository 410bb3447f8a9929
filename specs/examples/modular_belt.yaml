fdd: 1
kind: des
name: belt
description: >
  A conveyor belt, one component of a modular plant (with modular_sorter.yaml). A started belt
  hands a part to the sorter ('pass', shared with the sorter) before it stops; a jammed belt
  stops without passing its part and stays stopped.
places: [idle, run, moved, jammed, jidle]
events:
  - start
  - stop
  - pass
  - {name: jam, observable: false, fault: true}
initial: idle
transitions:
  - {from: idle, to: run, event: start}
  - {from: run, to: moved, event: pass}
  - {from: moved, to: idle, event: stop}
  - {from: run, to: jammed, event: jam}
  - {from: jammed, to: jidle, event: stop}
