// The reference at one instant, in chained-form coordinates: zd, zd', ud, ud'. What a reference produces and
// what the controller receives (beside the measured states); it satisfies zd1' = ud1, zd2' = ud2.
#pragma once

namespace t3tune {

struct ReferenceSample {
  double zd[3] = {0.0, 0.0, 0.0};
  double zd_dot[3] = {0.0, 0.0, 0.0};
  double ud[2] = {0.0, 0.0};
  double ud_dot[2] = {0.0, 0.0};
};

}  // namespace t3tune
