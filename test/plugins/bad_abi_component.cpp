// Test fixture: a component built for another component ABI.
#include <lineup/core/component.hpp>

namespace fixture {
class OldAbi final : public lineup::Component {
 public:
  void on_configure(lineup::Context&) override {}
};
}  // namespace fixture

LINEUP_REGISTER_COMPONENT_WITH_ABI(fixture::OldAbi, 999)
