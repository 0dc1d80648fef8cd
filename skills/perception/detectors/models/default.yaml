names: [cola, orange juice, milk, water, iced tea, crisps, cookies, chocolate bar,
  cereal, apple, orange, banana, lemon, pear, cup, mug, bowl, plate, spoon, fork,
  knife, sponge, soap, cleaner, postcard, candle]
stride: 4
input: [240, 320]
arch: centernet-small
sizes:
  cola: [0.066, 0.066, 0.122]
  orange juice: [0.07, 0.07, 0.2]
  milk: [0.07, 0.07, 0.2]
  water: [0.065, 0.065, 0.22]
  iced tea: [0.065, 0.065, 0.2]
  crisps: [0.15, 0.06, 0.2]
  cookies: [0.15, 0.05, 0.2]
  chocolate bar: [0.15, 0.05, 0.015]
  cereal: [0.19, 0.07, 0.28]
  apple: [0.075, 0.075, 0.075]
  orange: [0.075, 0.075, 0.075]
  banana: [0.18, 0.04, 0.04]
  lemon: [0.06, 0.06, 0.06]
  pear: [0.065, 0.065, 0.1]
  cup: [0.08, 0.08, 0.1]
  mug: [0.11, 0.08, 0.1]
  bowl: [0.16, 0.16, 0.06]
  plate: [0.24, 0.24, 0.02]
  spoon: [0.17, 0.035, 0.006]
  fork: [0.18, 0.03, 0.006]
  knife: [0.2, 0.02, 0.006]
  sponge: [0.1, 0.07, 0.04]
  soap: [0.06, 0.06, 0.18]
  cleaner: [0.08, 0.08, 0.25]
  postcard: [0.15, 0.1, 0.003]
  candle: [0.06, 0.06, 0.1]
siblings:
- [orange juice, cereal]
- [crisps, sponge]
- [spoon, fork, knife]
profiles:
  spoon:
  - [0.119, 0.021]
  - [0.051, 0.035]
  fork:
  - [0.126, 0.018]
  - [0.054, 0.03]
  knife:
  - [0.14, 0.012]
  - [0.06, 0.02]
