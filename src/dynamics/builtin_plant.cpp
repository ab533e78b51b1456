#include "t3tune/dynamics/builtin_plant.hpp"

namespace t3tune {

double UnknownDynamics::FDifference(const double* zd, const double* e, double t, const double* u) const {
  const double z[3] = {zd[0] + e[0], zd[1] + e[1], zd[2] + e[2]};
  return F(z, t, u) - F(zd, t, u);
}

nlohmann::json BuiltinPlant::Describe() const {
  return {{"kind", PlantFunctionToString(plant_.function)}, {"disturbance", DisturbanceToString(plant_.disturbance)}};
}

const PlantPtr& CaseStudyPlant() {
  static const PlantPtr plant = std::make_shared<BuiltinPlant>();
  return plant;
}

}  // namespace t3tune
