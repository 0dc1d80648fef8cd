# A small arena built to clash (gpsr-language.md §1.5, vocabulary clashes): "white shirt" is an
# object and a clothing description, "orange" a colour, a fruit and part of "orange juice",
# "laundry" a room beside "laundry table", "side table" inside "bedside table", "dishwasher"
# inside "dishwasher tab", "kitchen" inside "kitchen table", and "Paris" a name and a location.
rooms: [kitchen, laundry, bedroom, living room]
locations:
  - {name: kitchen table, room: kitchen, placement: true, category: dishes}
  - {name: dishwasher, room: kitchen, placement: true, category: dishes}
  - {name: laundry table, room: laundry, placement: true, category: clothes}
  - {name: laundry trash bin, room: laundry, placement: false}
  - {name: side table, room: living room, placement: true, category: drinks}
  - {name: bedside table, room: bedroom, placement: true, category: fruits}
  - {name: Paris, room: living room, placement: false}
  - {name: exit, room: living room, placement: false}
  - {name: entrance, room: living room, placement: false}
names: [Paris, Robin, Robin, Ana]
categories:
  - {singular: clothing, plural: clothes}
  - {singular: fruit, plural: fruits}
  - {singular: drink, plural: drinks}
  - {singular: dish, plural: dishes}
  - {singular: cleaning supply, plural: cleaning supplies}
objects:
  - {name: white shirt, category: clothes}
  - {name: blue shirt, category: clothes}
  - {name: orange, category: fruits}
  - {name: orange juice, category: drinks}
  - {name: cola, category: drinks}
  - {name: plate, category: dishes}
  - {name: dishwasher tab, category: cleaning supplies}
