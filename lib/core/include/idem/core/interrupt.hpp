// Cooperative interruption. The tool runner installs handlers for SIGINT and SIGTERM that set a
// flag; long loops call check_interrupt(), which throws idem::Interrupted (exit 130) so that
// stack unwinding removes temporary outputs. A second signal terminates at once (the handler
// restores the default action), still leaving only temporary names behind.
#pragma once

namespace idem {

void install_interrupt_handlers();
bool interrupt_requested();
// Throws Interrupted if a signal arrived.
void check_interrupt();
// For tests: pretend a signal arrived (or clear the flag).
void set_interrupt_requested(bool value);

}  // namespace idem
