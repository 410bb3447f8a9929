fdd: 1
kind: des
name: pump_indicator
description: >
  A standby pump whose wear shows only on demand: a worn pump idles like a sound one ('tick')
  and fails to start ('timeout') when a demand comes. Not diagnosable (a worn pump may never
  be asked), but I-diagnosable with the indicator 'demand'.
places: [idle, starting, running, worn, wstarting]
events:
  - tick
  - demand
  - start
  - stop
  - timeout
  - {name: wear, observable: false, fault: true}
initial: idle
transitions:
  - {from: idle, to: idle, event: tick}
  - {from: idle, to: starting, event: demand}
  - {from: starting, to: running, event: start}
  - {from: running, to: idle, event: stop}
  - {from: idle, to: worn, event: wear}
  - {from: worn, to: worn, event: tick}
  - {from: worn, to: wstarting, event: demand}
  - {from: wstarting, to: worn, event: timeout}
