rate: 200
lod: [2, 6, 8]
methods: [acf, yw, burg, mcov, allan, ml]
wavelet: db4
