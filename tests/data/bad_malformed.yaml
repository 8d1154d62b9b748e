name: bad
units: si
length: [1, 2
