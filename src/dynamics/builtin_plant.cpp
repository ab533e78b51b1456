#include "t3tune/dynamics/builtin_plant.hpp"

namespace t3tune {

const char* PlantFunctionToString(PlantFunction f) {
  switch (f) {
    case PlantFunction::kCaseStudy: return "case_study";
    case PlantFunction::kMild: return "mild";
    case PlantFunction::kZero: return "zero";
  }
  return "unknown";
}

bool StringToPlantFunction(const std::string& name, PlantFunction* f) {
  if (name == "case_study") *f = PlantFunction::kCaseStudy;
  else if (name == "mild") *f = PlantFunction::kMild;
  else if (name == "zero") *f = PlantFunction::kZero;
  else return false;
  return true;
}

const char* DisturbanceToString(Disturbance d) { return d == Disturbance::kCaseStudy ? "case_study" : "zero"; }

bool StringToDisturbance(const std::string& name, Disturbance* d) {
  if (name == "case_study") *d = Disturbance::kCaseStudy;
  else if (name == "zero") *d = Disturbance::kZero;
  else return false;
  return true;
}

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
