// Merging of path results.
#include "continuation/records.hpp"

namespace phigamma {

void append_path(PathResult& into, PathResult from) {
  const int family_offset = static_cast<int>(into.families.size());
  const int event_offset = static_cast<int>(into.events.size());
  auto shift = [](int& index, int offset) {
    if (index >= 0) index += offset;
  };
  for (FamilyRecord& f : from.families) {
    f.id += family_offset;
    shift(f.start_event, event_offset);
    shift(f.end_event, event_offset);
    into.families.push_back(std::move(f));
  }
  for (EventRecord& e : from.events) {
    shift(e.family_before, family_offset);
    shift(e.family_after, family_offset);
    into.events.push_back(std::move(e));
  }
  if (into.completed && !from.completed) into.message = from.message;
  into.completed = into.completed && from.completed;
  into.unjammed = into.unjammed || from.unjammed;
  into.final_state = std::move(from.final_state);
  into.steps += from.steps;
  into.rejected_steps += from.rejected_steps;
  into.corrector_iterations += from.corrector_iterations;
}

}  // namespace phigamma
