# RoboCup@Home 2024 Eindhoven arena vocabulary, converted from ../shared/reference/arenas/eindhoven2024.json
# (source: RoboCupAtHome/Eindhoven2024 @ de556ffc: names/names.md, maps/location_names.md, maps/room_names.md, objects/objects.md).
# The source lists no room per location, so none is given. Objects carry the category of the
# objects.md section they are listed under. "Robin" is listed twice in names.md, kept as in the source.
rooms: [hallway, office, kitchen, living room]

locations:
  - {name: hallway cabinet, placement: true}
  - {name: entrance, placement: false}
  - {name: desk, placement: true, category: decorations}
  - {name: shelf, placement: true, category: cleaning supplies}
  - {name: coathanger, placement: false}
  - {name: exit, placement: false}
  - {name: TV table, placement: true}  # the source says category "toys", which no object has
  - {name: lounge chair, placement: false}
  - {name: lamp, placement: false}
  - {name: couch, placement: false}
  - {name: coffee table, placement: true, category: fruits}
  - {name: trashcan, placement: false}
  - {name: kitchen cabinet, placement: true, category: drinks}
  - {name: dinner table, placement: true, category: snacks}
  - {name: dishwasher, placement: true, category: dishes}
  - {name: kitchen counter, placement: true, category: food}

names: [Sophie, Julia, Emma, Sara, Laura, Hayley, Susan, Fleur, Robin, John, Liam, Lucas, William, Kevin, Jesse, Noah, Harrie, Peter, Robin]

categories:
  - {singular: cleaning supply, plural: cleaning supplies}
  - {singular: drink, plural: drinks}
  - {singular: food, plural: food}
  - {singular: decoration, plural: decorations}
  - {singular: fruit, plural: fruits}
  - {singular: snack, plural: snacks}
  - {singular: dish, plural: dishes}

objects:
  - {name: soap, category: cleaning supplies}
  - {name: dishwasher tab, category: cleaning supplies}
  - {name: washcloth, category: cleaning supplies}
  - {name: sponges, category: cleaning supplies}
  - {name: cola, category: drinks}
  - {name: ice tea, category: drinks}
  - {name: water, category: drinks}
  - {name: milk, category: drinks}
  - {name: big coke, category: drinks}
  - {name: fanta, category: drinks}
  - {name: dubbelfris, category: drinks}
  - {name: cornflakes, category: food}
  - {name: pea soup, category: food}
  - {name: curry, category: food}
  - {name: pancake mix, category: food}
  - {name: hagelslag, category: food}
  - {name: sausages, category: food}
  - {name: mayonaise, category: food}
  - {name: candle, category: decorations}
  - {name: pear, category: fruits}
  - {name: plum, category: fruits}
  - {name: peach, category: fruits}
  - {name: lemon, category: fruits}
  - {name: orange, category: fruits}
  - {name: strawberry, category: fruits}
  - {name: banana, category: fruits}
  - {name: apple, category: fruits}
  - {name: stroopwafel, category: snacks}
  - {name: candy, category: snacks}
  - {name: liquorice, category: snacks}
  - {name: crisps, category: snacks}
  - {name: pringles, category: snacks}
  - {name: tictac, category: snacks}
  - {name: spoon, category: dishes}
  - {name: plate, category: dishes}
  - {name: cup, category: dishes}
  - {name: fork, category: dishes}
  - {name: bowl, category: dishes}
  - {name: knife, category: dishes}
