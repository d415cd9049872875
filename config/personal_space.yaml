# Personal space of a person standing in line (paper, Section 2): radius in metres over the
# direction from the body's facing, in degrees (0 = straight ahead, 180 = straight behind; the
# same on the left and the right). Between entries the radius is cosine-eased. Read by the line
# model (components/line_model) for the stand_in_line behaviour; docs/line_model.md.
#
# LABELLED ESTIMATES, NOT THE PAPER'S MEASUREMENTS. The paper's Figure 3 (its measured sizes) is
# not in our copy of the text. These numbers follow the proxemics literature: Hall's personal
# zone 0.45-1.2 m, people keep more distance to another's front than to their back (Hayduk 1981,
# via Jung et al. 2016), and real queues keep 0.6-1.2 m centre to centre (Fruin 1971; queue design
# guides). For two people facing the counter they give 0.65 (closest) to 1.05 m (farthest)
# centre to centre. Sources: /work/shared/notes/personal-space.md. Replace them with measured
# values when there are some.
provenance: "estimate (proxemics literature), not the paper's Figure 3"
radii:
  - {direction_deg: 0, radius_m: 0.65}     # front
  - {direction_deg: 45, radius_m: 0.55}    # front-diagonal
  - {direction_deg: 90, radius_m: 0.45}    # side
  - {direction_deg: 135, radius_m: 0.40}   # back-diagonal
  - {direction_deg: 180, radius_m: 0.40}   # back
