[rate]: 200
