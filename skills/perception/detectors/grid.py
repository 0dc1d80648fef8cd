"""The input size and output stride of homebot's CenterNet, torch-free: the trainer's target and crop
code (and its tests) use them without importing PyTorch; :mod:`.net` builds the network to them."""

STRIDE = 4
INPUT_HW = (240, 320)
