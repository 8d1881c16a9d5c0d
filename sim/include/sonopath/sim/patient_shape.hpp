#pragma once

namespace sonopath::sim {

// Parametric patient. Neck: an elliptic cylinder about the NECK→HEAD axis; defaults give a circumference of
// ≈ 35 cm, between the 33.5 cm (women) and 38 cm (men) cut-offs of docs/sources.md (Neck), wider left–right.
struct PatientShape {
  double neck_semi_lateral_m = 0.060;  // left–right semi-axis
  double neck_semi_ap_m = 0.050;       // front–back semi-axis
  double neck_bottom_m = -0.05;        // below NECK: merges into the torso
  double neck_top_m = 0.13;            // above NECK: the head body starts here
  // Share of a head turn taken by the neck (the rest by the head on it): the neck twists as the head turns.
  double neck_twist_share = 0.4;
};

}  // namespace sonopath::sim
