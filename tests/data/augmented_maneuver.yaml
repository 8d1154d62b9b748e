name: augmented_turn
duration: 20
model: augmented
options: {race_model: off}
initial: {u_lengths_per_s: 0.3}
controls:
  rudder: [[0, 0], [2, 0], [3, 20]]
