name: bad_event
duration: 5
initial: {u: 1.0}
events:
  - {type: snap_roll, rudder: 10}
