/* Segue skill ABI extension "segue.status/1": what the skill's last evaluate() concluded
 * (running, converged, grasped, failed), for a sequencer's termination conditions. */
#ifndef SEGUE_ABI_EXT_STATUS_H
#define SEGUE_ABI_EXT_STATUS_H

#include "../macros.h"
#include "../skill.h"
#include "../status.h"

SEGUE_EXTERN_C_BEGIN

/* Instance extension id, passed to segue_skill_t.get_extension(). */
#define SEGUE_STATUS_EXTENSION_ID "segue.status/1"

/* Progress after the last evaluate(); RUNNING before the first and after reset(). */
typedef enum segue_progress {
   SEGUE_PROGRESS_RUNNING = 0,   /* still moving toward the target */
   SEGUE_PROGRESS_CONVERGED = 1, /* at the target within the skill's tolerance */
   SEGUE_PROGRESS_GRASPED = 2,   /* stopped inside the configured grasp-success window */
   SEGUE_PROGRESS_FAILED = 3     /* stopped outside every success condition */
} segue_progress_t;

/* The "segue.status/1" function table. Owned by the plugin, valid until the instance's
 * destroy(); frozen: a changed table gets a new id. */
typedef struct segue_status_extension {
   /* Writes the progress of `self`'s last evaluate() to `*progress` (required).
    * Returns SEGUE_ERR_INVALID_ARGUMENT if self or progress is NULL.
    * [instance-thread][realtime] No allocation; call it between evaluate() calls. */
   segue_status_t(SEGUE_ABI *get_progress)(const segue_skill_t *self,
                                           segue_progress_t    *progress,
                                           segue_error_t       *err);
} segue_status_extension_t;

SEGUE_EXTERN_C_END

#endif /* SEGUE_ABI_EXT_STATUS_H */
