// How the executor reaches a skill: one real-time call per control step (docs/method.md §1: skills
// are black boxes that map the current value of their quantities, the time and the phase to a
// desired value). The host adapts a plugin's SkillInstance to it; tests and embedders may implement
// it in process.
#pragma once

namespace segue::exec {

struct SkillEvaluator {
   virtual ~SkillEvaluator() = default;

   // Computes the skill's outputs for one control step.
   //   state  the current values of the skill's channels' quantities (ambient), concatenated in
   //   channel
   //          order at BlendLayout::Channel::state_offset; state_size =
   //          BlendLayout::Skill::state_size. Owned by the executor, valid for the call only.
   //   phase  task progress s ∈ [0, 1]; time [s] since the start; dt [s] the control period.
   //   out    the outputs at BlendLayout::Channel::output_offset / output_size: a target-level
   //   channel
   //          writes the desired point (ambient), a velocity-level channel the tangent rate (per
   //          second). Owned by the executor; out_size = BlendLayout::Skill::output_size.
   // Returns 0 on success, any other value is an error code (then last_error() says why); the
   // executor then commands zero joint velocity and reports this skill. [realtime] must not
   // allocate, block or throw.
   virtual int evaluate(const double *state,
                        int           state_size,
                        double        phase,
                        double        time,
                        double        dt,
                        double       *out,
                        int           out_size) noexcept = 0;

   // A NUL-terminated description of the last error, owned by the skill, valid until the next
   // evaluate(); never NULL (empty when there was no error). [realtime]
   virtual const char *last_error() const noexcept = 0;
};

} // namespace segue::exec
