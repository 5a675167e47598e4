rate: 200
lodd: [2, 6]
