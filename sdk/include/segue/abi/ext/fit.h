/* Segue skill ABI extension "segue.fit/1": learn a skill's parameters from demonstrations.
 * Specification: docs/abi.md, section "segue.fit/1". */
#ifndef SEGUE_ABI_EXT_FIT_H
#define SEGUE_ABI_EXT_FIT_H

#include <stddef.h>
#include <stdint.h>

#include "../macros.h"
#include "../skill.h"
#include "../status.h"

SEGUE_EXTERN_C_BEGIN

/* Instance extension id, passed to segue_skill_t.get_extension(). */
#define SEGUE_FIT_EXTENSION_ID "segue.fit/1"

/* One demonstration: time-stamped samples of the skill's channel values (the same layout as
 * segue_state_t.values: every channel's ambient value, concatenated in channel order).
 * Owned by the caller, read-only, valid only during fit(). Size-stamped like segue_state_t.
 * [instance-thread] */
typedef struct segue_demonstration {
   uint32_t struct_size;  /* = sizeof(segue_demonstration_t) of the caller's header */
   uint32_t sample_count; /* number of samples (rows) */
   uint32_t values_size;  /* doubles per sample: the instance descriptor's sum of channel dims */
   /* sample_count time stamps in seconds, strictly increasing (any origin). */
   const double *time;
   /* sample_count * values_size doubles, row-major: sample i starts at values[i * values_size]. */
   const double *values;
} segue_demonstration_t;

/* Smallest struct_size a plugin accepts. */
#define SEGUE_DEMONSTRATION_SIZE_1                                                                 \
   ((uint32_t)(offsetof(segue_demonstration_t, values) + sizeof(const double *)))

/* The "segue.fit/1" function table. Owned by the plugin, valid until the instance's destroy();
 * frozen: a changed table gets a new id. */
typedef struct segue_fit_extension {
   /* Learns the skill's model from `demo_count` >= 1 demonstrations, using the hyper-parameters
    * of the config the instance was created with. On SEGUE_OK the instance behaves as if it had
    * been created with the learned config (see get_model), and that config is kept inside the
    * instance until the next fit() or destroy(). On failure the instance keeps its previous
    * model.
    * Returns SEGUE_ERR_INVALID_ARGUMENT for unusable demonstrations (NULL pointers, wrong
    * values_size, fewer samples than the model needs, non-finite values, time not strictly
    * increasing or zero duration, unit quaternions that are not unit), with a message naming
    * the demonstration, the sample and the field; SEGUE_ERR_NUMERICAL if learning produced no
    * finite model. Never returns a model that breaks the skill's guarantees (e.g. an unstable
    * DS): it fails instead.
    * [instance-thread] Not realtime: allocates, may take seconds. */
   segue_status_t(SEGUE_ABI *fit)(const segue_skill_t         *self,
                                  const segue_demonstration_t *demos,
                                  uint32_t                     demo_count,
                                  segue_error_t               *err);

   /* Copies the learned config, a NUL-terminated UTF-8 JSON object that the skill's create()
    * accepts (the creation config plus the learned "model"), into the caller-owned `buffer` of
    * `capacity` bytes. `*size` (required) receives the length including the NUL. If capacity is
    * too small (or buffer is NULL) nothing is copied, *size is set and SEGUE_ERR_INVALID_ARGUMENT
    * is returned, so a caller may ask for the size first. SEGUE_ERR_BAD_STATE before a
    * successful fit().
    * [instance-thread] */
   segue_status_t(SEGUE_ABI *get_model)(
       const segue_skill_t *self, char *buffer, size_t capacity, size_t *size, segue_error_t *err);
} segue_fit_extension_t;

SEGUE_EXTERN_C_END

#endif /* SEGUE_ABI_EXT_FIT_H */
