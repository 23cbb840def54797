name: bad
scene: base.yaml
members:
  - {name: "../up", set: {params.D: 0.1}}
  - {name: "a b", set: {params.D: 0.2}}
