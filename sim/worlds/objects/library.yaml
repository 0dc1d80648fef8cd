# The object library: one model per arena object name, built from primitives by sim.objects.
#   shape: box | cylinder | sphere | capsule | cup | mug | bowl | plate | utensil | card
#   size:  bounding box [x, y, z] in metres (a cylinder's diameter is x; a capsule lies along x
#          when x is its longest side); mass in kg; friction is the lateral (Coulomb) coefficient;
#   kind:  what a person would call it (can, bottle, box, fruit, cup, bowl, dish, spoon, fork, postcard)
cola:          {shape: cylinder, size: [0.066, 0.066, 0.122], mass: 0.35, colour: red,         friction: 0.9, category: drinks, kind: can}
orange juice:  {shape: box,      size: [0.07, 0.07, 0.20],     mass: 0.50, colour: orange,      friction: 0.9, category: drinks, kind: box}
milk:          {shape: box,      size: [0.07, 0.07, 0.20],     mass: 0.50, colour: white,       friction: 0.9, category: drinks, kind: box}
water:         {shape: cylinder, size: [0.065, 0.065, 0.22],   mass: 0.50, colour: light blue,  friction: 0.8, category: drinks, kind: bottle}
iced tea:      {shape: cylinder, size: [0.065, 0.065, 0.20],   mass: 0.45, colour: brown,       friction: 0.8, category: drinks, kind: bottle}
crisps:        {shape: box,      size: [0.15, 0.06, 0.20],     mass: 0.10, colour: yellow,      friction: 0.9, category: snacks, kind: box}
cookies:       {shape: box,      size: [0.15, 0.05, 0.20],     mass: 0.20, colour: blue,        friction: 0.9, category: snacks, kind: box}
chocolate bar: {shape: box,      size: [0.15, 0.05, 0.015],    mass: 0.10, colour: purple,      friction: 0.9, category: snacks, kind: box}
cereal:        {shape: box,      size: [0.19, 0.07, 0.28],     mass: 0.40, colour: orange,      friction: 0.9, category: snacks, kind: box}
apple:         {shape: sphere,   size: [0.075, 0.075, 0.075],  mass: 0.20, colour: red,         friction: 1.0, category: fruits, kind: fruit}
orange:        {shape: sphere,   size: [0.075, 0.075, 0.075],  mass: 0.20, colour: orange,      friction: 1.0, category: fruits, kind: fruit}
banana:        {shape: capsule,  size: [0.18, 0.04, 0.04],     mass: 0.15, colour: yellow,      friction: 1.0, category: fruits, kind: fruit}
lemon:         {shape: sphere,   size: [0.06, 0.06, 0.06],     mass: 0.10, colour: yellow,      friction: 1.0, category: fruits, kind: fruit}
pear:          {shape: capsule,  size: [0.065, 0.065, 0.10],   mass: 0.18, colour: green,       friction: 1.0, category: fruits, kind: fruit}
cup:           {shape: cup,      size: [0.08, 0.08, 0.10],     mass: 0.15, colour: white,       friction: 0.8, category: dishes, kind: cup}
mug:           {shape: mug,      size: [0.11, 0.08, 0.10],     mass: 0.30, colour: blue,        friction: 0.8, category: dishes, kind: cup}
bowl:          {shape: bowl,     size: [0.16, 0.16, 0.06],     mass: 0.25, colour: white,       friction: 0.8, category: dishes, kind: bowl}
plate:         {shape: plate,    size: [0.24, 0.24, 0.02],     mass: 0.40, colour: white,       friction: 0.8, category: dishes, kind: dish}
spoon:         {shape: utensil,  size: [0.17, 0.035, 0.012],   mass: 0.04, colour: steel,       friction: 0.6, category: cutlery, kind: spoon}
fork:          {shape: utensil,  size: [0.18, 0.03, 0.012],    mass: 0.04, colour: steel,       friction: 0.6, category: cutlery, kind: fork}
knife:         {shape: utensil,  size: [0.20, 0.02, 0.012],    mass: 0.05, colour: steel,       friction: 0.6, category: cutlery, kind: knife}
sponge:        {shape: box,      size: [0.10, 0.07, 0.04],     mass: 0.03, colour: yellow,      friction: 1.2, category: cleaning supplies, kind: sponge}
soap:          {shape: cylinder, size: [0.06, 0.06, 0.18],     mass: 0.30, colour: green,       friction: 0.8, category: cleaning supplies, kind: bottle}
cleaner:       {shape: cylinder, size: [0.08, 0.08, 0.25],     mass: 0.60, colour: blue,        friction: 0.8, category: cleaning supplies, kind: bottle}
postcard:      {shape: card,     size: [0.15, 0.10, 0.003],    mass: 0.01, colour: light blue,  friction: 0.9, category: decorations, kind: postcard}
candle:        {shape: cylinder, size: [0.06, 0.06, 0.10],     mass: 0.15, colour: cream,       friction: 0.8, category: decorations, kind: candle}
