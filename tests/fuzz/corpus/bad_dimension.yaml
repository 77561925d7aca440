name: x
dimension: 4
