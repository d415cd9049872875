host: {name: x, domian: 3}
components: []
