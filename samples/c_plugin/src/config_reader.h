/* config_reader.h: a header-only reader, in C11, for a skill's JSON config (no JSON library).
 *
 * It checks the whole text against the JSON grammar (RFC 8259: objects, arrays, strings with
 * escapes, numbers, true/false/null; nesting up to CR_MAX_DEPTH) and records each value as a token
 * in a caller-owned array, then answers the questions a skill's create() asks, each failure a
 * one-line message naming the key, as the ABI asks (docs/abi.md §3):
 *
 *   cr_token  tokens[64];
 *   cr_doc    doc;
 *   double    gain = 1.0, goal[8];
 *   uint32_t  n;
 *   if (!cr_parse(&doc, config_json, tokens, 64) ||                  // "config: ..." on failure
 *       !cr_only_keys(&doc, (const char *[]){"goal", "gain", NULL}) ||  // unknown or repeated keys
 *       !cr_numbers(&doc, "goal", goal, 1, 8, &n) ||                  // required array of numbers
 *       !cr_number(&doc, "gain", &gain))                              // optional number
 *      return fail(doc.message);
 *
 * Keys are those of the top-level object, compared byte for byte with their text between the
 * quotes (a key written with escapes, "\u0067oal", is not "goal": it is reported as unknown).
 * Numbers are converted with strtod, so the host must run in the "C" numeric locale (the `segue`
 * host does; it never calls setlocale). Copy this file into your plugin and extend it (strings,
 * nested objects) as your config needs: it is a sample, not part of the ABI. */
#ifndef SEGUE_SAMPLE_CONFIG_READER_H
#define SEGUE_SAMPLE_CONFIG_READER_H

#include <math.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define CR_MAX_DEPTH 32

typedef enum cr_type { CR_OBJECT, CR_ARRAY, CR_STRING, CR_NUMBER, CR_LITERAL } cr_type;

/* One JSON value (or object key): its type and its text [start, end) in the config. `next` is
 * the index of the first token after the value and everything inside it. */
typedef struct cr_token {
   cr_type  type;
   uint32_t start, end;
   uint32_t next;
   uint32_t size; /* members of an object, elements of an array */
} cr_token;

typedef struct cr_doc {
   const char *text;
   cr_token   *tokens;
   uint32_t    capacity, count;
   char        message[256]; /* the last failure, one line: "config key 'gain': expected ..." */
} cr_doc;

/* ---- parsing ---- */

static inline bool cr_fail_at(cr_doc *doc, const char *p, const char *problem) {
   snprintf(doc->message, sizeof doc->message, "config: %s at byte %u", problem,
            (unsigned)(p - doc->text));
   return false;
}

static inline const char *cr_skip_space(const char *p) {
   while (*p == ' ' || *p == '\t' || *p == '\n' || *p == '\r')
      ++p;
   return p;
}

static inline bool cr_push(cr_doc *doc, const char *p, cr_type type, uint32_t *index) {
   if (doc->count == doc->capacity)
      return cr_fail_at(doc, p, "too many values for this skill's config");
   *index = doc->count++;
   doc->tokens[*index].type = type;
   doc->tokens[*index].start = (uint32_t)(p - doc->text);
   doc->tokens[*index].size = 0;
   return true;
}

static inline bool cr_close(cr_doc *doc, uint32_t index, const char *end) {
   doc->tokens[index].end = (uint32_t)(end - doc->text);
   doc->tokens[index].next = doc->count;
   return true;
}

static inline bool cr_value(cr_doc *doc, const char **pp, int depth);

static inline bool cr_string(cr_doc *doc, const char **pp) {
   const char *p = *pp + 1;
   uint32_t    index;
   if (!cr_push(doc, *pp, CR_STRING, &index))
      return false;
   for (;; ++p) {
      const unsigned char c = (unsigned char)*p;
      if (c == '"')
         break;
      if (c == '\0')
         return cr_fail_at(doc, p, "unterminated string");
      if (c < 0x20)
         return cr_fail_at(doc, p, "control character in a string");
      if (c == '\\') {
         ++p;
         if (*p == 'u') {
            for (int i = 1; i <= 4; ++i)
               if (!((p[i] >= '0' && p[i] <= '9') || (p[i] >= 'a' && p[i] <= 'f') ||
                     (p[i] >= 'A' && p[i] <= 'F')))
                  return cr_fail_at(doc, p, "bad \\u escape");
            p += 4;
         } else if (*p == '\0' || strchr("\"\\/bfnrt", *p) == NULL) {
            return cr_fail_at(doc, p, "bad escape");
         }
      }
   }
   *pp = p + 1;
   return cr_close(doc, index, *pp);
}

static inline bool cr_digits(const char **pp) {
   const char *p = *pp;
   while (**pp >= '0' && **pp <= '9')
      ++*pp;
   return *pp != p;
}

static inline bool cr_number_token(cr_doc *doc, const char **pp) {
   const char *p = *pp;
   uint32_t    index;
   if (!cr_push(doc, p, CR_NUMBER, &index))
      return false;
   if (*p == '-')
      ++p;
   if (*p == '0')
      ++p;
   else if (!cr_digits(&p))
      return cr_fail_at(doc, p, "bad number");
   if (*p == '.' && (++p, !cr_digits(&p)))
      return cr_fail_at(doc, p, "bad number");
   if (*p == 'e' || *p == 'E') {
      ++p;
      if (*p == '+' || *p == '-')
         ++p;
      if (!cr_digits(&p))
         return cr_fail_at(doc, p, "bad number");
   }
   *pp = p;
   return cr_close(doc, index, p);
}

/* An object or an array: `open` is '{' or '['. */
static inline bool cr_container(cr_doc *doc, const char **pp, int depth) {
   const bool  object = **pp == '{';
   const char  close = object ? '}' : ']';
   const char *p = cr_skip_space(*pp + 1);
   uint32_t    index;
   if (depth >= CR_MAX_DEPTH)
      return cr_fail_at(doc, *pp, "nested too deeply");
   if (!cr_push(doc, *pp, object ? CR_OBJECT : CR_ARRAY, &index))
      return false;
   if (*p != close)
      for (;;) {
         if (object) {
            if (*p != '"')
               return cr_fail_at(doc, p, "expected a key in quotes");
            if (!cr_string(doc, &p))
               return false;
            p = cr_skip_space(p);
            if (*p != ':')
               return cr_fail_at(doc, p, "expected ':'");
            p = cr_skip_space(p + 1);
         }
         if (!cr_value(doc, &p, depth + 1))
            return false;
         doc->tokens[index].size++;
         p = cr_skip_space(p);
         if (*p == close)
            break;
         if (*p != ',')
            return cr_fail_at(doc, p, object ? "expected ',' or '}'" : "expected ',' or ']'");
         p = cr_skip_space(p + 1);
      }
   *pp = p + 1;
   return cr_close(doc, index, *pp);
}

static inline bool cr_value(cr_doc *doc, const char **pp, int depth) {
   static const char *const literals[] = {"true", "false", "null"};
   const char              *p = *pp;
   if (*p == '{' || *p == '[')
      return cr_container(doc, pp, depth);
   if (*p == '"')
      return cr_string(doc, pp);
   if (*p == '-' || (*p >= '0' && *p <= '9'))
      return cr_number_token(doc, pp);
   for (int i = 0; i < 3; ++i) {
      const size_t n = strlen(literals[i]);
      if (strncmp(p, literals[i], n) == 0) {
         uint32_t index;
         if (!cr_push(doc, p, CR_LITERAL, &index))
            return false;
         *pp = p + n;
         return cr_close(doc, index, *pp);
      }
   }
   return cr_fail_at(doc, p, *p == '\0' ? "unexpected end" : "expected a JSON value");
}

/* Parses `text` (NUL-terminated) into `tokens`; the top level must be an object. */
static inline bool cr_parse(cr_doc *doc, const char *text, cr_token *tokens, uint32_t capacity) {
   const char *p;
   doc->text = text != NULL ? text : "";
   doc->tokens = tokens;
   doc->capacity = capacity;
   doc->count = 0;
   doc->message[0] = '\0';
   p = cr_skip_space(doc->text);
   if (*p != '{') {
      snprintf(doc->message, sizeof doc->message, "config: expected a JSON object");
      return false;
   }
   if (!cr_value(doc, &p, 0))
      return false;
   p = cr_skip_space(p);
   return *p == '\0' || cr_fail_at(doc, p, "text after the object");
}

/* ---- questions about the top-level object ---- */

/* The key's text, printable ASCII only, for messages (one line, whatever the config holds). */
static inline void cr_key_text(const cr_doc *doc, const cr_token *key, char *buffer, size_t size) {
   size_t n = 0;
   for (uint32_t i = key->start + 1; i + 1 < key->end && n + 1 < size && n < 64; ++i) {
      const unsigned char c = (unsigned char)doc->text[i];
      buffer[n++] = c >= 0x20 && c < 0x7f ? (char)c : '?';
   }
   buffer[n] = '\0';
}

static inline bool cr_key_is(const cr_doc *doc, const cr_token *key, const char *name) {
   const size_t n = strlen(name);
   return key->end - key->start == n + 2 && strncmp(doc->text + key->start + 1, name, n) == 0;
}

/* The index of the value of top-level `key`, or 0 if absent (token 0 is the object itself). */
static inline uint32_t cr_find(const cr_doc *doc, const char *key) {
   for (uint32_t k = 1; k < doc->count; k = doc->tokens[k + 1].next)
      if (cr_key_is(doc, &doc->tokens[k], key))
         return k + 1;
   return 0;
}

/* Every top-level key is one of `allowed` (NULL-terminated) and appears once. */
static inline bool cr_only_keys(cr_doc *doc, const char *const *allowed) {
   for (uint32_t k = 1; k < doc->count; k = doc->tokens[k + 1].next) {
      const cr_token *key = &doc->tokens[k];
      char            name[72];
      bool            known = false;
      for (const char *const *a = allowed; *a != NULL && !known; ++a)
         known = cr_key_is(doc, key, *a);
      cr_key_text(doc, key, name, sizeof name);
      if (!known) {
         snprintf(doc->message, sizeof doc->message, "config key '%s': unknown key", name);
         return false;
      }
      for (uint32_t j = 1; j < k; j = doc->tokens[j + 1].next)
         if (doc->tokens[j].end - doc->tokens[j].start == key->end - key->start &&
             strncmp(doc->text + doc->tokens[j].start, doc->text + key->start,
                     key->end - key->start) == 0) {
            snprintf(doc->message, sizeof doc->message, "config key '%s': given twice", name);
            return false;
         }
   }
   return true;
}

static inline bool cr_to_double(const cr_doc *doc, const cr_token *t, double *out) {
   char buffer[64];
   if (t->type != CR_NUMBER || t->end - t->start >= sizeof buffer)
      return false;
   memcpy(buffer, doc->text + t->start, t->end - t->start);
   buffer[t->end - t->start] = '\0';
   *out = strtod(buffer, NULL);
   return isfinite(*out);
}

/* Optional number `key`: *out keeps its value (the default) when the key is absent. */
static inline bool cr_number(cr_doc *doc, const char *key, double *out) {
   const uint32_t v = cr_find(doc, key);
   if (v != 0 && !cr_to_double(doc, &doc->tokens[v], out)) {
      snprintf(doc->message, sizeof doc->message, "config key '%s': expected a finite number", key);
      return false;
   }
   return true;
}

/* Required array `key` of `min` to `max` finite numbers into out[0, *count). */
static inline bool
cr_numbers(cr_doc *doc, const char *key, double *out, uint32_t min, uint32_t max, uint32_t *count) {
   const uint32_t  v = cr_find(doc, key);
   const cr_token *array = v != 0 ? &doc->tokens[v] : NULL;
   if (array == NULL) {
      snprintf(doc->message, sizeof doc->message, "config key '%s': missing (required)", key);
      return false;
   }
   if (array->type != CR_ARRAY || array->size < min || array->size > max) {
      snprintf(doc->message, sizeof doc->message,
               "config key '%s': expected an array of %u to %u numbers", key, (unsigned)min,
               (unsigned)max);
      return false;
   }
   for (uint32_t i = 0, t = v + 1; i < array->size; ++i, t = doc->tokens[t].next)
      if (!cr_to_double(doc, &doc->tokens[t], &out[i])) {
         snprintf(doc->message, sizeof doc->message,
                  "config key '%s[%u]': expected a finite number", key, (unsigned)i);
         return false;
      }
   *count = array->size;
   return true;
}

#endif /* SEGUE_SAMPLE_CONFIG_READER_H */
