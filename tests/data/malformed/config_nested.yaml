rate: 200
lod: [2, [6, 8]]
