#include "intervention/core/recogniser.h"

#include "intervention/core/recognisers/stuck.h"

namespace usar::intervention {

std::unique_ptr<Recogniser> make_recogniser(const RecogniserConfig& cfg) {
  if (cfg.type == "stuck") return std::make_unique<StuckRecogniser>(cfg.params);
  return nullptr;
}

}  // namespace usar::intervention
