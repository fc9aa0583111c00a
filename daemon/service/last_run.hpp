// last_run.hpp: the previous run's output page at start-up — its unclean stop logged, and the
// engine started from the outputs it left.
#pragma once

#include "engine/engine.hpp"

namespace spmscan::service {

/// Before the engine starts: logs what its output page held before this process — an unclean
/// stop as a warning with the last state, fault, outputs, time and pid; a corrupt or foreign
/// page as a warning (then ignored); a page that cannot be written as an error — and, when
/// the outputs were left away from park on this boot, starts the engine from them
/// (Engine::set_initial_outputs), logging any clamp.
void resume_from_last_run(engine::Engine& e);

}  // namespace spmscan::service
