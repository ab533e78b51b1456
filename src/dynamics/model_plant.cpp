#include "t3tune/dynamics/model_plant.hpp"

#include <algorithm>
#include <stdexcept>

namespace t3tune {

ModelPlant::ModelPlant(FlsModel model, std::string source) : source_(std::move(source)) {
  std::string why;
  if (!model.IsValid(&why)) throw std::invalid_argument("ModelPlant: " + why);
  for (const FlsInput& in : model.inputs) {
    static const char* kNames[4] = {"z1", "z2", "z3", "t"};
    const auto it = std::find(kNames, kNames + 4, in.name);
    if (it == kNames + 4) {
      throw std::invalid_argument("model input '" + in.name + "' is not one of z1, z2, z3, t");
    }
    input_index_.push_back(static_cast<int>(it - kNames));
    lo_.push_back(*std::min_element(in.centres.begin(), in.centres.end()));
    hi_.push_back(*std::max_element(in.centres.begin(), in.centres.end()));
  }
  model_ = std::make_shared<const FlsModel>(std::move(model));
  layout_ = std::make_shared<const FlsLayout>(*model_);
  flat_ = std::make_shared<const FlsFlatParameters>(*model_);
  ws_ = std::make_unique<FlsWorkspace<double>>(*layout_);
  x_.resize(input_index_.size());
}

ModelPlant::ModelPlant(const ModelPlant& other)
    : model_(other.model_),
      source_(other.source_),
      input_index_(other.input_index_),
      lo_(other.lo_),
      hi_(other.hi_),
      layout_(other.layout_),
      flat_(other.flat_),
      ws_(std::make_unique<FlsWorkspace<double>>(*other.layout_)),
      x_(other.x_.size()) {}

double ModelPlant::F(const double* z, double t, const double*) const {
  bool outside = false;
  for (size_t i = 0; i < input_index_.size(); ++i) {
    const double v = input_index_[i] == 3 ? t : z[input_index_[i]];
    outside = outside || v < lo_[i] || v > hi_[i];
    x_[i] = v;  // the evaluator clamps
  }
  ++calls_;
  clamped_ += outside ? 1 : 0;
  return EvaluateFls(*layout_, flat_->View(), x_.data(), ws_.get());
}

std::unique_ptr<UnknownDynamics> ModelPlant::Clone() const { return std::unique_ptr<UnknownDynamics>(new ModelPlant(*this)); }

nlohmann::json ModelPlant::Describe() const { return {{"kind", "model"}, {"file", source_}}; }

double ModelPlant::ExtrapolationFraction() const {
  return calls_ > 0 ? static_cast<double>(clamped_) / static_cast<double>(calls_) : 0.0;
}

}  // namespace t3tune
