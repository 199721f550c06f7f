/* org.example.c_reach: a skill plugin in plain C11, against the ABI headers only (docs/abi.md).
 * Drives a euclidean quantity of any dimension towards a goal:
 *   desired position = x + gain * (goal - x)
 * The channel's dim is SEGUE_DIM_CONFIGURED in the factory descriptor; each instance carries its
 * own descriptor with the dim of its config's goal. The config is read by config_reader.h. */
#include <segue/abi/segue.h>

#include "config_reader.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define REACH_MAX_DIM 1024u

/* The config's JSON Schema. `examples` is what `segue check-plugin` creates instances with; every
 * property has a type and additionalProperties is false, so the suite also checks that wrong
 * types and unknown keys are rejected with a message naming the key. */
static const char reach_schema[] =
    "{\"$schema\": \"https://json-schema.org/draft/2020-12/schema\","
    " \"title\": \"org.example.c_reach config\", \"type\": \"object\","
    " \"properties\": {"
    "   \"goal\": {\"type\": \"array\", \"items\": {\"type\": \"number\"}, \"minItems\": 1,"
    "              \"maxItems\": 1024,"
    "              \"description\": \"the goal position; its length is the channel's dimension\"},"
    "   \"gain\": {\"type\": \"number\", \"minimum\": 0, \"maximum\": 1, \"default\": 1,"
    "              \"description\": \"fraction of the error removed per evaluation\"}},"
    " \"required\": [\"goal\"], \"additionalProperties\": false,"
    " \"examples\": [{\"goal\": [0.5, -0.25]}, {\"goal\": [1.0, 2.0, 3.0], \"gain\": 0.2}]}";

static const segue_channel_t        factory_channel = {sizeof(segue_channel_t), "position",
                                                       SEGUE_GEOMETRY_EUCLIDEAN, SEGUE_DIM_CONFIGURED,
                                                       SEGUE_LEVEL_TARGET};
static const segue_channel_t *const factory_channels[] = {&factory_channel};

static const segue_descriptor_t factory_descriptor = {
    sizeof(segue_descriptor_t),
    "org.example.c_reach",                               /* id: reverse-DNS, unique */
    "Reach a goal (C)",                                  /* name */
    "1.0.0",                                             /* the skill's version */
    "Example Corp",                                      /* vendor */
    "Desired position = x + gain * (goal - x), in C11.", /* description */
    reach_schema,                                        /* config schema */
    1,                                                   /* channel_count */
    factory_channels,                                    /* channels */
    NULL,                                                /* url */
    NULL};                                               /* keywords */

/* One instance: its function table first (the host's pointer), its resolved descriptor, its
 * parameters. Everything is allocated in create(); evaluate() allocates nothing. */
typedef struct reach {
   segue_skill_t          abi;
   segue_descriptor_t     descriptor;
   segue_channel_t        channel;
   const segue_channel_t *channels[1];
   double                 gain;
   uint32_t               dim;
   double                 goal[]; /* dim values */
} reach_t;

static segue_status_t fail(segue_error_t *err, segue_status_t code, const char *message) {
   if (err != NULL) {
      err->code = code;
      snprintf(err->message, sizeof err->message, "%s", message);
   }
   return code;
}

static segue_status_t SEGUE_ABI reach_reset(const segue_skill_t *self, segue_error_t *err) {
   (void)self; /* stateless: nothing to reset */
   (void)err;
   return SEGUE_OK;
}

static segue_status_t SEGUE_ABI reach_evaluate(const segue_skill_t *self,
                                               const segue_state_t *state,
                                               double               phase,
                                               double              *out,
                                               uint32_t             out_size,
                                               segue_error_t       *err) {
   const reach_t *reach = (const reach_t *)self->plugin_data;
   uint32_t       i;
   if (state == NULL || out == NULL || state->struct_size < SEGUE_STATE_SIZE_1_0 ||
       state->values == NULL || state->values_size != reach->dim || out_size != reach->dim)
      return fail(err, SEGUE_ERR_INVALID_ARGUMENT,
                  "c_reach: expected a state and an output of the goal's size");
   if (!(phase >= 0.0 && phase <= 1.0))
      return fail(err, SEGUE_ERR_INVALID_ARGUMENT, "c_reach: phase outside [0, 1]");
   for (i = 0; i < reach->dim; ++i)
      if (!isfinite(state->values[i]))
         return fail(err, SEGUE_ERR_INVALID_ARGUMENT, "c_reach: a state value is not finite");
   for (i = 0; i < reach->dim; ++i) {
      const double x = state->values[i];
      const double desired = x + reach->gain * (reach->goal[i] - x);
      if (!isfinite(desired)) /* goal - x can overflow for x near the largest double */
         return fail(err, SEGUE_ERR_NUMERICAL, "c_reach: the output overflows");
      out[i] = desired;
   }
   return SEGUE_OK;
}

static const void *SEGUE_ABI reach_get_extension(const segue_skill_t *self, const char *id) {
   (void)self;
   (void)id;
   return NULL; /* no extension */
}

static void SEGUE_ABI reach_destroy(const segue_skill_t *self) {
   free(self->plugin_data);
}

/* Reads and checks the whole config; fills goal/dim/gain of `reach` or returns the message. */
static bool read_config(const char *config_json, reach_t **out, segue_error_t *err) {
   static const char *const keys[] = {"goal", "gain", NULL};
   double                   goal[REACH_MAX_DIM];
   double                   gain = 1.0;
   uint32_t                 dim = 0;
   reach_t                 *reach;
   cr_doc                   doc;
   /* Every token starts at its own byte of the text: one token per byte is always enough. */
   const size_t capacity = config_json != NULL ? strlen(config_json) + 1 : 1;
   cr_token    *tokens = (cr_token *)malloc(capacity * sizeof *tokens);
   bool         ok;
   if (tokens == NULL || capacity > UINT32_MAX) {
      free(tokens);
      fail(err, SEGUE_ERR_INVALID_CONFIG, "config: too large");
      return false;
   }
   ok = cr_parse(&doc, config_json, tokens, (uint32_t)capacity) && cr_only_keys(&doc, keys) &&
        cr_numbers(&doc, "goal", goal, 1, REACH_MAX_DIM, &dim) && cr_number(&doc, "gain", &gain);
   if (ok && !(gain >= 0.0 && gain <= 1.0)) {
      snprintf(doc.message, sizeof doc.message, "config key 'gain': expected a number in [0, 1]");
      ok = false;
   }
   free(tokens);
   if (!ok) {
      fail(err, SEGUE_ERR_INVALID_CONFIG, doc.message);
      return false;
   }
   reach = (reach_t *)calloc(1, sizeof *reach + dim * sizeof(double));
   if (reach == NULL) {
      fail(err, SEGUE_ERR_INTERNAL, "c_reach: out of memory");
      return false;
   }
   memcpy(reach->goal, goal, dim * sizeof(double));
   reach->dim = dim;
   reach->gain = gain;
   *out = reach;
   return true;
}

static uint32_t SEGUE_ABI get_skill_count(const segue_skill_factory_t *factory) {
   (void)factory;
   return 1;
}

static const segue_descriptor_t *SEGUE_ABI
get_skill_descriptor(const segue_skill_factory_t *factory, uint32_t index) {
   (void)factory;
   return index == 0 ? &factory_descriptor : NULL;
}

static const segue_skill_t *SEGUE_ABI create(const segue_skill_factory_t *factory,
                                             const segue_host_t          *host,
                                             const char                  *id,
                                             const char                  *config_json,
                                             segue_error_t               *err) {
   reach_t *reach = NULL;
   (void)factory;
   (void)host; /* never called during create() (docs/abi.md §3) */
   if (id == NULL || strcmp(id, factory_descriptor.id) != 0) {
      fail(err, SEGUE_ERR_UNSUPPORTED, "c_reach: unknown skill id");
      return NULL;
   }
   if (!read_config(config_json, &reach, err))
      return NULL;
   /* The instance descriptor: the factory's, with the channel's dim resolved. */
   reach->channel = factory_channel;
   reach->channel.dim = reach->dim;
   reach->channels[0] = &reach->channel;
   reach->descriptor = factory_descriptor;
   reach->descriptor.channels = reach->channels;
   reach->abi.descriptor = &reach->descriptor;
   reach->abi.plugin_data = reach;
   reach->abi.reset = reach_reset;
   reach->abi.evaluate = reach_evaluate;
   reach->abi.get_extension = reach_get_extension;
   reach->abi.destroy = reach_destroy;
   return &reach->abi;
}

static const segue_skill_factory_t factory = {get_skill_count, get_skill_descriptor, create};

static bool SEGUE_ABI entry_init(const char *library_path) {
   (void)library_path; /* nothing to set up: no global state */
   return true;
}

static void SEGUE_ABI entry_deinit(void) {}

static const void *SEGUE_ABI entry_get_factory(const char *factory_id) {
   if (factory_id != NULL && strcmp(factory_id, SEGUE_SKILL_FACTORY_ID) == 0)
      return &factory;
   return NULL;
}

/* The library's one exported symbol. */
SEGUE_EXPORT const segue_entry_t segue_entry = {SEGUE_ABI_VERSION_INIT, entry_init, entry_deinit,
                                                entry_get_factory};
