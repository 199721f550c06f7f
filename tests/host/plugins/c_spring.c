/* A skill plugin in plain C11, written against the ABI headers only (no helper):
 * org.segue.test.c_spring, one euclidean velocity channel "point" of dim 3,
 * out = stiffness * (anchor - x) with anchor = (1, 2, 3) and stiffness 2 (or the "stiffness"
 * number given in the config, parsed with strtod to stay dependency-free). */
#include <segue/abi/segue.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct spring {
   segue_skill_t abi;
   double        stiffness;
   int           evaluations;
} spring_t;

static const segue_channel_t  point_channel = {sizeof(segue_channel_t), "point",
                                               SEGUE_GEOMETRY_EUCLIDEAN, 3, SEGUE_LEVEL_VELOCITY};
static const segue_channel_t *channels[] = {&point_channel};

static const segue_descriptor_t descriptor = {sizeof(segue_descriptor_t),
                                              "org.segue.test.c_spring",
                                              "C spring",
                                              "0.1.0",
                                              "Segue tests",
                                              "A velocity-level spring written in plain C.",
                                              "{\"type\": \"object\"}",
                                              1,
                                              channels,
                                              NULL,
                                              NULL};

static void set_error(segue_error_t *err, segue_status_t code, const char *message) {
   if (err != NULL) {
      err->code = code;
      snprintf(err->message, sizeof err->message, "%s", message);
   }
}

static segue_status_t SEGUE_ABI spring_reset(const segue_skill_t *self, segue_error_t *err) {
   (void)err;
   ((spring_t *)self->plugin_data)->evaluations = 0;
   return SEGUE_OK;
}

static segue_status_t SEGUE_ABI spring_evaluate(const segue_skill_t *self,
                                                const segue_state_t *state,
                                                double               phase,
                                                double              *out,
                                                uint32_t             out_size,
                                                segue_error_t       *err) {
   static const double anchor[3] = {1.0, 2.0, 3.0};
   spring_t           *spring = (spring_t *)self->plugin_data;
   uint32_t            i;
   if (state == NULL || out == NULL || state->struct_size < SEGUE_STATE_SIZE_1_0 ||
       state->values_size != 3 || out_size != 3) {
      set_error(err, SEGUE_ERR_INVALID_ARGUMENT, "c_spring: expected 3 state and 3 output values");
      return SEGUE_ERR_INVALID_ARGUMENT;
   }
   if (!(phase >= 0.0 && phase <= 1.0)) {
      set_error(err, SEGUE_ERR_INVALID_ARGUMENT, "c_spring: phase outside [0, 1]");
      return SEGUE_ERR_INVALID_ARGUMENT;
   }
   for (i = 0; i < 3; ++i)
      out[i] = spring->stiffness * (anchor[i] - state->values[i]);
   spring->evaluations++;
   return SEGUE_OK;
}

static const void *SEGUE_ABI spring_get_extension(const segue_skill_t *self, const char *id) {
   (void)self;
   (void)id;
   return NULL;
}

static void SEGUE_ABI spring_destroy(const segue_skill_t *self) {
   free(self->plugin_data);
}

static uint32_t SEGUE_ABI get_skill_count(const segue_skill_factory_t *factory) {
   (void)factory;
   return 1;
}

static const segue_descriptor_t *SEGUE_ABI
get_skill_descriptor(const segue_skill_factory_t *factory, uint32_t index) {
   (void)factory;
   return index == 0 ? &descriptor : NULL;
}

static const segue_skill_t *SEGUE_ABI create(const segue_skill_factory_t *factory,
                                             const segue_host_t          *host,
                                             const char                  *id,
                                             const char                  *config_json,
                                             segue_error_t               *err) {
   spring_t   *spring;
   const char *key;
   (void)factory;
   (void)host;
   if (id == NULL || strcmp(id, descriptor.id) != 0) {
      set_error(err, SEGUE_ERR_UNSUPPORTED, "c_spring: unknown skill id");
      return NULL;
   }
   while (config_json != NULL && (*config_json == ' ' || *config_json == '\n'))
      ++config_json;
   if (config_json == NULL || *config_json != '{') {
      set_error(err, SEGUE_ERR_INVALID_CONFIG, "config: expected a JSON object");
      return NULL;
   }
   spring = (spring_t *)calloc(1, sizeof *spring);
   if (spring == NULL) {
      set_error(err, SEGUE_ERR_INTERNAL, "c_spring: out of memory");
      return NULL;
   }
   spring->stiffness = 2.0;
   key = strstr(config_json, "\"stiffness\"");
   if (key != NULL) {
      const char *colon = strchr(key, ':');
      char       *end = NULL;
      spring->stiffness = colon != NULL ? strtod(colon + 1, &end) : NAN;
      if (colon == NULL || end == colon + 1 || !isfinite(spring->stiffness)) {
         free(spring);
         set_error(err, SEGUE_ERR_INVALID_CONFIG, "config key 'stiffness': expected a number");
         return NULL;
      }
   }
   spring->abi.descriptor = &descriptor;
   spring->abi.plugin_data = spring;
   spring->abi.reset = spring_reset;
   spring->abi.evaluate = spring_evaluate;
   spring->abi.get_extension = spring_get_extension;
   spring->abi.destroy = spring_destroy;
   return &spring->abi;
}

static const segue_skill_factory_t factory = {get_skill_count, get_skill_descriptor, create};

static int init_count = 0;

static bool SEGUE_ABI entry_init(const char *library_path) {
   (void)library_path;
   ++init_count;
   return true;
}

static void SEGUE_ABI entry_deinit(void) {
   --init_count;
}

static const void *SEGUE_ABI entry_get_factory(const char *factory_id) {
   if (factory_id != NULL && strcmp(factory_id, SEGUE_SKILL_FACTORY_ID) == 0)
      return &factory;
   return NULL;
}

SEGUE_EXPORT const segue_entry_t segue_entry = {SEGUE_ABI_VERSION_INIT, entry_init, entry_deinit,
                                                entry_get_factory};
