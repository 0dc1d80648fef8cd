# A small two-room test lab: the worlds tests and benchmarks use (fast to load), and a short
# example of the world file format (see apartment.yaml for a whole home). Metres, degrees.
rooms: [lab, annex]

locations:
  - {name: work table, room: lab, placement: true, category: drinks}
  - {name: side table, room: lab, placement: true, category: decorations}
  - {name: drawer cabinet, room: annex, placement: true}
  - {name: refrigerator, room: annex, placement: true, category: drinks}

names: [Robin, Sam]

categories:
  - {singular: drink, plural: drinks}
  - {singular: fruit, plural: fruits}
  - {singular: decoration, plural: decorations}

objects:
  - {name: cola, category: drinks}
  - {name: apple, category: fruits}
  - {name: postcard, category: decorations}

robot_start: [2.0, 2.0, 180]

floorplan:
  wall_height: 2.2
  wall_thickness: 0.1
  rooms:
    lab:   {min: [0.0, 0.0], max: [4.0, 4.0]}
    annex: {min: [4.0, 0.0], max: [7.0, 4.0]}
  doorways:
    - name: lab door
      between: [lab, annex]
      center: [4.0, 2.0]
      width: 1.0
      door: {hinge: south, opens_into: annex, lever: true, latch_angle_deg: 30}

furniture:
  - {name: work table, kind: table, room: lab, pose: [1.0, 2.0, 0], size: [0.6, 1.0, 0.72], approach: [1.9, 2.0, 180]}
  - {name: side table, kind: table, room: lab, pose: [2.0, 0.5, 90], size: [0.5, 0.8, 0.72], approach: [2.0, 1.3, -90]}
  - {name: drawer cabinet, kind: drawer_cabinet, room: annex, pose: [6.7, 1.0, 180], size: [0.45, 0.6, 0.8], drawers: 3, colour: white, approach: [5.9, 1.0, 0]}
  - {name: refrigerator, kind: refrigerator, room: annex, pose: [6.6, 3.0, 180], size: [0.7, 0.7, 1.6], shelves: 3, colour: white, approach: [5.6, 3.0, 0]}

placements:
  - {object: cola, location: work table, at: [0.15, 0.0], jitter: 0.0}
  - {object: apple, location: work table, at: [0.0, 0.35]}
  - {object: postcard, location: side table, at: [0.05, 0.0], jitter: 0.0}

people:
  - {name: Robin, room: annex, pose: [5.5, 0.6, 90], gesture: pointing_left, clothing: {colour: orange, type: jacket}}
