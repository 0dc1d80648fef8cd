# The default simulated home: a furnished five-room apartment.
#
# The top-level keys rooms, locations, names, objects and categories are the arena vocabulary of
# DESIGN.md: the command language parses with exactly the world that is simulated. The geometry
# (walls, doorways, furniture, object placements, people) lives beside them in this file.
rooms: [kitchen, living room, bedroom, office, hallway]

locations:
  - {name: kitchen table, room: kitchen, placement: true, category: dishes}
  - {name: kitchen counter, room: kitchen, placement: true, category: snacks}
  - {name: refrigerator, room: kitchen, placement: true, category: drinks}
  - {name: sink, room: kitchen, placement: true, category: cutlery}
  - {name: trash bin, room: kitchen, placement: false}
  - {name: couch, room: living room, placement: false}
  - {name: coffee table, room: living room, placement: true, category: fruits}
  - {name: side table, room: living room, placement: true, category: drinks}
  - {name: bookshelf, room: living room, placement: true, category: decorations}
  - {name: bed, room: bedroom, placement: true}
  - {name: bedside table, room: bedroom, placement: true, category: decorations}
  - {name: drawer cabinet, room: bedroom, placement: true, category: cleaning supplies}
  - {name: desk, room: office, placement: true, category: snacks}
  - {name: office chair, room: office, placement: false}
  - {name: entrance, room: hallway, placement: false}
  - {name: coat rack, room: hallway, placement: false}
  - {name: hallway cabinet, room: hallway, placement: true, category: cleaning supplies}

names: [Alex, Jamie, Morgan, Charlie, Robin, Sam, Taylor, Jordan]

categories:
  - {singular: drink, plural: drinks}
  - {singular: snack, plural: snacks}
  - {singular: fruit, plural: fruits}
  - {singular: dish, plural: dishes}
  - {singular: cutlery, plural: cutlery}
  - {singular: cleaning supply, plural: cleaning supplies}
  - {singular: decoration, plural: decorations}

objects:
  - {name: cola, category: drinks}
  - {name: orange juice, category: drinks}
  - {name: milk, category: drinks}
  - {name: water, category: drinks}
  - {name: iced tea, category: drinks}
  - {name: crisps, category: snacks}
  - {name: cookies, category: snacks}
  - {name: chocolate bar, category: snacks}
  - {name: cereal, category: snacks}
  - {name: apple, category: fruits}
  - {name: orange, category: fruits}
  - {name: banana, category: fruits}
  - {name: lemon, category: fruits}
  - {name: pear, category: fruits}
  - {name: cup, category: dishes}
  - {name: bowl, category: dishes}
  - {name: plate, category: dishes}
  - {name: mug, category: dishes}
  - {name: spoon, category: cutlery}
  - {name: fork, category: cutlery}
  - {name: knife, category: cutlery}
  - {name: sponge, category: cleaning supplies}
  - {name: soap, category: cleaning supplies}
  - {name: cleaner, category: cleaning supplies}
  - {name: postcard, category: decorations}
  - {name: candle, category: decorations}
