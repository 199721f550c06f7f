/* Segue skill ABI: a skill instance (the object the host evaluates every control step). */
#ifndef SEGUE_ABI_SKILL_H
#define SEGUE_ABI_SKILL_H

#include <stddef.h>
#include <stdint.h>

#include "descriptor.h"
#include "macros.h"
#include "status.h"

SEGUE_EXTERN_C_BEGIN

/* The measured state passed to evaluate(). Owned by the host, read-only, valid only during the
 * call. Size-stamped: fields are only appended; a plugin reads a field added after 1.0 only if
 * struct_size covers it.
 * [instance-thread]: only read inside evaluate(), on the calling thread. */
typedef struct segue_state {
   uint32_t struct_size; /* = sizeof(segue_state_t) of the host's header */
   /* Number of doubles in `values`: the sum of the channels' `dim`. */
   uint32_t values_size;
   /* The current value of every channel's bound quantity, concatenated in channel order (a unit
    * quaternion as w, x, y, z). */
   const double *values;
   double        time; /* seconds since the start of the run (or since the last reset), >= 0 */
   double        dt;   /* the host's control period in seconds, > 0 */
} segue_state_t;

/* Smallest struct_size a plugin accepts (every 1.0 field present). */
#define SEGUE_STATE_SIZE_1_0 ((uint32_t)(offsetof(segue_state_t, dt) + sizeof(double)))

/* A skill instance: a frozen function table whose first argument is always the instance itself.
 * Created by factory.create(), owned by the host until it calls destroy(). New capabilities are
 * extensions (get_extension), never new members.
 * Threads: one instance is used by one thread at a time ([instance-thread]); different instances
 * (also of the same skill) may be used from different threads concurrently, so a plugin MUST NOT
 * keep unsynchronised mutable global state. */
typedef struct segue_skill {
   /* The instance descriptor: the factory descriptor with every channel's geometry and dim
    * resolved by the config. Owned by the plugin, valid until destroy().
    * [thread-safe] */
   const segue_descriptor_t *descriptor;

   void *plugin_data; /* reserved for the plugin; the host MUST NOT touch it. [instance-thread] */

   /* Returns the instance to the state it had right after create() (clears filters, timers,
    * internal phase). An instance is ready to evaluate right after create(); reset() is not
    * required before the first evaluate().
    * [instance-thread] */
   segue_status_t(SEGUE_ABI *reset)(const struct segue_skill *self, segue_error_t *err);

   /* Computes the skill's outputs for the measured `state` at `phase` in [0, 1] and writes them
    * into `out`: `out_size` doubles owned by the host, the channels' outputs concatenated in
    * channel order (segue_channel_output_size() each). The plugin MUST return
    * SEGUE_ERR_INVALID_ARGUMENT if state->values_size or out_size differ from the descriptor's
    * sums, or phase is not within [0, 1]. On success every output is finite; on failure the
    * contents of `out` are unspecified. MUST NOT write outside out[0, out_size) or into
    * state->values.
    * [instance-thread][realtime]: no allocation, locks, I/O or unbounded loops. */
   segue_status_t(SEGUE_ABI *evaluate)(const struct segue_skill *self,
                                       const segue_state_t      *state,
                                       double                    phase,
                                       double                   *out,
                                       uint32_t                  out_size,
                                       segue_error_t            *err);

   /* Returns the instance extension `id` (e.g. "segue.lyapunov/1"), or NULL if unsupported. The
    * returned table is owned by the plugin, valid until destroy(), and its functions take this
    * instance as first argument.
    * [thread-safe] */
   const void *(SEGUE_ABI *get_extension)(const struct segue_skill *self, const char *id);

   /* Frees the instance. `self` is invalid afterwards. Called exactly once.
    * [instance-thread] */
   void(SEGUE_ABI *destroy)(const struct segue_skill *self);
} segue_skill_t;

SEGUE_EXTERN_C_END

#endif /* SEGUE_ABI_SKILL_H */
