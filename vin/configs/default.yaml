# Training configuration of the committed default model (vin/models/default): the Jan 2026 VIN v3
# run (paper table 9) with fewer epochs for a 2-core machine. Every key: nbv_vin train --print-config.
epochs: 30
learning_rate: 0.0008
weight_decay: 0.013244782
loss: coral
coverage_strength: 0.6
coverage_anneal_epochs: 6
lr_factor: 0.4
lr_patience: 2
early_stopping_patience: 15
seed: 0
