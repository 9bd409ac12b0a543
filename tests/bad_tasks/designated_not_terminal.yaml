designated: [12]
