host: {name: a
components: [
