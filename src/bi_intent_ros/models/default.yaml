format: bi-intent-model
version: 1
checksum: 31e04c0f706c9eff74727916fd7a745d48f5dbcb190012f14962cd71ea0ec9f6
model:
  kind: discrete_bn
  name: bayesian_intention
  modalities: [head, hand, velocity]
  objects: [milk, banana, cereal]
  alpha: 1.0
  feature_params: {gamma_h: 0.8726646259971648, gamma_v: 2.2689280275926285, velocity_window: 4, min_speed: 0.15, hand: right,
    head_method: auto}
  counts_shape: [3, 3, 3, 3]
  counts: [28.0, 2.0, 7.0, 83.0, 9.0, 0.0, 0.0, 0.0, 0.0, 6.0, 1.0, 2.0, 9.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0,
    0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 9.0, 6.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 33.0, 56.0, 35.0, 11.0, 0.0, 5.0, 0.0, 0.0, 0.0,
    2.0, 4.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 2.0, 0.0, 0.0, 2.0,
    0.0, 0.0, 0.0, 2.0, 2.0, 36.0, 1.0, 2.0, 84.0, 0.0, 0.0, 0.0]
