format: bi-intent-model
version: 1
checksum: 24001b95a499e497a5166e1b97671b1ed639ff79a156445bac64d90ac27c619c
model:
  kind: discrete_bn
  name: bayesian_intention
  modalities: [head, hand, velocity]
  objects: [milk, banana, cereal]
  alpha: 1.0
  feature_params: {gamma_h: 0.8726646259971648, gamma_v: 2.2689280275926285, velocity_window: 4, min_speed: 0.25, hand: right,
    head_method: auto}
  counts_shape: [3, 3, 3, 3]
  counts: [18.0, 0.0, 2.0, 75.0, 2.0, 0.0, 0.0, 0.0, 0.0, 3.0, 1.0, 1.0, 9.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
    0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 6.0, 6.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 22.0, 48.0, 22.0, 5.0, 0.0, 4.0, 0.0, 0.0, 0.0,
    2.0, 4.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 2.0,
    0.0, 0.0, 0.0, 0.0, 1.0, 27.0, 0.0, 2.0, 81.0, 0.0, 0.0, 0.0]
