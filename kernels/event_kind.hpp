#pragma once
/// The kinds of event the stepper locates and applies (docs/model.md §1, §6).
/// Shared by the kernels (which raise them), analysis (which reduces them) and the CLI
/// (which writes them to events.csv by name).
#include <string_view>

namespace podia {

enum class EventKind : int {
  detach = 0,    ///< an attached foot passed l_max and let go (start of the recovery stroke)
  attach = 1,    ///< a foot planted a new ground point (start of a power stroke)
  push = 2,      ///< an attached foot switched to pushing (foot behind the body point)
  pull = 3,      ///< an attached foot switched to pulling (foot ahead of the body point)
  touch = 4,     ///< a body point reached the terrain: the run fails (docs/model.md §4 clause b)
  kink = 5,      ///< an attached foot crossed a kink of Phi (l = l_min or the peak): it changes no
                 ///< state, only ends the sub-step; the stepper reports it only when asked
                 ///< (StepConfig::report_kinks), so events.csv and the analysis never see it
  adhesion = 6,  ///< an attached foot let go: its tension passed the adhesion limit (not a step)
  friction = 7,  ///< an attached foot let go: its tangential load passed mu times its compression
  capped = 8,    ///< a step used its max_events located rounds and events were still pending at
                 ///< its end: they were applied there (first order). Raised once per such step
                 ///< with foot = -1; runs count it (`capped_steps`), events.csv does not list it
};

constexpr std::string_view to_string(EventKind k) {
  switch (k) {
    case EventKind::detach:
      return "detach";
    case EventKind::attach:
      return "attach";
    case EventKind::push:
      return "push";
    case EventKind::pull:
      return "pull";
    case EventKind::touch:
      return "touch";
    case EventKind::kink:
      return "kink";
    case EventKind::adhesion:
      return "adhesion";
    case EventKind::friction:
      return "friction";
    case EventKind::capped:
      return "capped";
  }
  return "?";
}

}  // namespace podia
