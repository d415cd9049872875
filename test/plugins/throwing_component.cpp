// Test fixture: a component whose configure always throws.
#include <lineup/core/component.hpp>

#include <stdexcept>

namespace fixture {
class Throwing final : public lineup::Component {
 public:
  void on_configure(lineup::Context&) override { throw std::runtime_error("camera /dev/video9 not found"); }
};
}  // namespace fixture

LINEUP_REGISTER_COMPONENT(fixture::Throwing)
