name: [x
