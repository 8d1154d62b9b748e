name: ok
duration: 5
initial: {u: 1.0}
controls:
  rudder: [[0, 0], [1, 10]]
