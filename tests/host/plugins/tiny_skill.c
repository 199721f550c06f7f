/* One small C skill, compiled many times with different macros to make the compatibility and
 * rogue test libraries (see tests/host/CMakeLists.txt):
 *   TINY_ID "..."          skill id (default org.segue.test.tiny)
 *   TINY_ABI_MAJOR/MINOR   the ABI version the entry claims (default: this header's)
 *   TINY_OLD_MINOR         descriptor ends at the mandatory fields (struct_size = SIZE_MIN), the
 *                          optional trailing fields hold poison a reader must never touch
 *   TINY_NEW_MINOR         descriptor, channel and state carry extra trailing fields of a
 *                          hypothetical 1.9 header
 *   TINY_BAD_DESCRIPTOR    a unit-quaternion channel of dim 5
 *   TINY_UNDEFINED_SYMBOL  references a function no library defines (fails under RTLD_NOW)
 *   TINY_GONE_DEPENDENCY   calls into a shared library that is not on the loader's path
 *   TINY_NO_ENTRY          exports something, but not segue_entry
 *   TINY_LATE_WRITER       keeps the output pointer of the last evaluate; its extension
 *                          "org.segue.test.late_write/1" (a void (*)(void)) writes NaN through it
 *                          after the call returned, as a rogue plugin thread would
 * The skill: channel "value", euclidean dim 2, target level, desired = (0.5, -0.5). */
#include <segue/abi/segue.h>

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifndef TINY_ID
#define TINY_ID "org.segue.test.tiny"
#endif
#ifndef TINY_ABI_MAJOR
#define TINY_ABI_MAJOR SEGUE_ABI_VERSION_MAJOR
#endif
#ifndef TINY_ABI_MINOR
#define TINY_ABI_MINOR SEGUE_ABI_VERSION_MINOR
#endif

#ifdef TINY_BAD_DESCRIPTOR
#define TINY_GEOMETRY SEGUE_GEOMETRY_UNIT_QUATERNION
#define TINY_DIM 5
#else
#define TINY_GEOMETRY SEGUE_GEOMETRY_EUCLIDEAN
#define TINY_DIM 2
#endif

#ifdef TINY_UNDEFINED_SYMBOL
extern double segue_test_symbol_that_does_not_exist(void);
#endif
#ifdef TINY_GONE_DEPENDENCY
extern double segue_test_gone_value(void);
#endif

#ifdef TINY_NEW_MINOR
/* What a 1.9 header might have appended. */
typedef struct {
   segue_channel_t base;
   double          added_in_1_9;
} tiny_channel_t;
typedef struct {
   segue_descriptor_t base;
   const char        *added_in_1_9;
   double             also_added;
} tiny_descriptor_t;
typedef struct {
   segue_state_t base;
   const double *velocities; /* a 1.9 host would pass these */
} tiny_state_t;
static const tiny_channel_t channel = {
    {sizeof(tiny_channel_t), "value", TINY_GEOMETRY, TINY_DIM, SEGUE_LEVEL_TARGET}, 42.0};
#else
static const segue_channel_t channel = {sizeof(segue_channel_t), "value", TINY_GEOMETRY, TINY_DIM,
                                        SEGUE_LEVEL_TARGET};
#endif
static const segue_channel_t *channels[] = {(const segue_channel_t *)&channel};

#ifdef TINY_NEW_MINOR
static const tiny_descriptor_t descriptor_storage = {
    {sizeof(tiny_descriptor_t), TINY_ID, "Tiny (ABI 1.9)", "1.9.0", "Segue tests", "", "", 1,
     channels, "https://example.org/tiny", NULL},
    "a field this host does not know",
    3.5};
#define DESCRIPTOR (&descriptor_storage.base)
#elif defined(TINY_OLD_MINOR)
static const segue_descriptor_t descriptor_storage = {SEGUE_DESCRIPTOR_SIZE_MIN,
                                                      TINY_ID,
                                                      "Tiny (prefix only)",
                                                      "1.0.0",
                                                      "Segue tests",
                                                      "",
                                                      "",
                                                      1,
                                                      channels,
                                                      (const char *)(uintptr_t)1,
                                                      (const char *const *)(uintptr_t)1};
#define DESCRIPTOR (&descriptor_storage)
#else
static const segue_descriptor_t descriptor_storage = {sizeof(segue_descriptor_t),
                                                      TINY_ID,
                                                      "Tiny",
                                                      "1.0.0",
                                                      "Segue tests",
                                                      "",
                                                      "",
                                                      1,
                                                      channels,
                                                      NULL,
                                                      NULL};
#define DESCRIPTOR (&descriptor_storage)
#endif

static segue_status_t SEGUE_ABI tiny_reset(const segue_skill_t *self, segue_error_t *err) {
   (void)self;
   (void)err;
   return SEGUE_OK;
}

#ifdef TINY_LATE_WRITER
static double *late_out = NULL;

static void late_write(void) {
   if (late_out != NULL)
      late_out[0] = late_out[1] = NAN;
}
#endif

static segue_status_t SEGUE_ABI tiny_evaluate(const segue_skill_t *self,
                                              const segue_state_t *state,
                                              double               phase,
                                              double              *out,
                                              uint32_t             out_size,
                                              segue_error_t       *err) {
   (void)self;
   (void)phase;
   if (state == NULL || out == NULL || state->struct_size < SEGUE_STATE_SIZE_1_0 ||
       state->values_size != 2 || out_size != 2) {
      if (err != NULL) {
         err->code = SEGUE_ERR_INVALID_ARGUMENT;
         snprintf(err->message, sizeof err->message, "tiny: bad sizes");
      }
      return SEGUE_ERR_INVALID_ARGUMENT;
   }
   out[0] = 0.5;
   out[1] = -0.5;
#ifdef TINY_LATE_WRITER
   late_out = out;
#endif
#ifdef TINY_NEW_MINOR
   /* Read the newer field only if the host's struct has it. */
   if (state->struct_size >= sizeof(tiny_state_t)) {
      const tiny_state_t *s = (const tiny_state_t *)state;
      if (s->velocities != NULL)
         out[0] += 0.0 * s->velocities[0];
   }
#endif
#ifdef TINY_UNDEFINED_SYMBOL
   out[0] += segue_test_symbol_that_does_not_exist();
#endif
#ifdef TINY_GONE_DEPENDENCY
   out[0] += segue_test_gone_value();
#endif
   return SEGUE_OK;
}

static const void *SEGUE_ABI tiny_get_extension(const segue_skill_t *self, const char *id) {
   (void)self;
#ifdef TINY_LATE_WRITER
   static void (*const writer)(void) = late_write;
   if (id != NULL && strcmp(id, "org.segue.test.late_write/1") == 0)
      return &writer;
#endif
   (void)id;
   return NULL;
}

static void SEGUE_ABI tiny_destroy(const segue_skill_t *self) {
   free((void *)self);
}

static uint32_t SEGUE_ABI get_skill_count(const segue_skill_factory_t *factory) {
   (void)factory;
   return 1;
}

static const segue_descriptor_t *SEGUE_ABI
get_skill_descriptor(const segue_skill_factory_t *factory, uint32_t index) {
   (void)factory;
   return index == 0 ? DESCRIPTOR : NULL;
}

static const segue_skill_t *SEGUE_ABI create(const segue_skill_factory_t *factory,
                                             const segue_host_t          *host,
                                             const char                  *id,
                                             const char                  *config_json,
                                             segue_error_t               *err) {
   segue_skill_t *skill;
   (void)factory;
   (void)host;
   (void)config_json;
   if (id == NULL || strcmp(id, TINY_ID) != 0) {
      if (err != NULL) {
         err->code = SEGUE_ERR_UNSUPPORTED;
         snprintf(err->message, sizeof err->message, "tiny: unknown id");
      }
      return NULL;
   }
   skill = (segue_skill_t *)calloc(1, sizeof *skill);
   if (skill == NULL)
      return NULL;
   skill->descriptor = DESCRIPTOR;
   skill->plugin_data = NULL;
   skill->reset = tiny_reset;
   skill->evaluate = tiny_evaluate;
   skill->get_extension = tiny_get_extension;
   skill->destroy = tiny_destroy;
   return skill;
}

static const segue_skill_factory_t factory = {get_skill_count, get_skill_descriptor, create};

#if TINY_ABI_MAJOR != SEGUE_ABI_VERSION_MAJOR
/* A host must read abi_version and stop before calling anything. */
static bool SEGUE_ABI tiny_init(const char *library_path) {
   (void)library_path;
   abort();
}
#else
static bool SEGUE_ABI           tiny_init(const char *library_path) {
             (void)library_path;
             return true;
}
#endif

static void SEGUE_ABI tiny_deinit(void) {}

static const void *SEGUE_ABI tiny_get_factory(const char *factory_id) {
   if (factory_id != NULL && strcmp(factory_id, SEGUE_SKILL_FACTORY_ID) == 0)
      return &factory;
   return NULL;
}

#ifdef TINY_NO_ENTRY
SEGUE_EXPORT const segue_entry_t segue_entry_is_not_this_name = {
    {TINY_ABI_MAJOR, TINY_ABI_MINOR, 0}, tiny_init, tiny_deinit, tiny_get_factory};
#else
SEGUE_EXPORT const segue_entry_t segue_entry = {
    {TINY_ABI_MAJOR, TINY_ABI_MINOR, 0}, tiny_init, tiny_deinit, tiny_get_factory};
#endif
