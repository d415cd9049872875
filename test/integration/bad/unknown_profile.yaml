host: {name: x, dds_profile: no_such_profile}
components:
  - {name: t, library: talker}
