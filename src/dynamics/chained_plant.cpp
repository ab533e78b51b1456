#include "t3tune/dynamics/chained_plant.hpp"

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

}  // namespace t3tune
