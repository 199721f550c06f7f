/* Segue skill ABI: the skill factory (enumerate skills, create instances by id). */
#ifndef SEGUE_ABI_FACTORY_H
#define SEGUE_ABI_FACTORY_H

#include <stdint.h>

#include "descriptor.h"
#include "host.h"
#include "macros.h"
#include "skill.h"
#include "status.h"

SEGUE_EXTERN_C_BEGIN

/* Id passed to entry.get_factory(). A changed factory table gets a new id ("…/2"). */
#define SEGUE_SKILL_FACTORY_ID "segue.skill-factory/1"

/* Owned by the plugin, valid from entry.init() until entry.deinit(). Frozen function table.
 * [thread-safe]: every member. */
typedef struct segue_skill_factory {
   /* Number of skills in this library (>= 1).
    * [thread-safe] */
   uint32_t(SEGUE_ABI *get_skill_count)(const struct segue_skill_factory *factory);

   /* The descriptor of skill `index`, or NULL if index >= count. Immutable, owned by the
    * plugin, valid until entry.deinit().
    * [thread-safe] */
   const segue_descriptor_t *(SEGUE_ABI *get_skill_descriptor)(
       const struct segue_skill_factory *factory, uint32_t index);

   /* Creates an instance of the skill `id` configured by `config_json` (a NUL-terminated UTF-8
    * JSON object; "{}" for defaults). Returns NULL on failure and fills `err` (may be NULL):
    * SEGUE_ERR_INVALID_CONFIG with a message naming the offending key when the config is
    * malformed or violates the schema, SEGUE_ERR_UNSUPPORTED for an unknown id. The plugin copies
    * what it needs from config_json. `host` outlives the instance; the plugin MUST NOT call into
    * it from inside create().
    * [thread-safe] */
   const segue_skill_t *(SEGUE_ABI *create)(const struct segue_skill_factory *factory,
                                            const segue_host_t               *host,
                                            const char                       *id,
                                            const char                       *config_json,
                                            segue_error_t                    *err);
} segue_skill_factory_t;

SEGUE_EXTERN_C_END

#endif /* SEGUE_ABI_FACTORY_H */
