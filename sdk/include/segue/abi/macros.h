/* Segue skill ABI: portability macros shared by every ABI header. */
#ifndef SEGUE_ABI_MACROS_H
#define SEGUE_ABI_MACROS_H

/* Marks the one symbol a plugin exports (segue_entry). Plugins are built with hidden visibility,
 * so nothing else leaves the library. */
#if defined _WIN32 || defined __CYGWIN__
#define SEGUE_EXPORT __declspec(dllexport)
#define SEGUE_ABI __cdecl
#else
#define SEGUE_EXPORT __attribute__((visibility("default")))
#define SEGUE_ABI
#endif

#ifdef __cplusplus
#define SEGUE_EXTERN_C_BEGIN extern "C" {
#define SEGUE_EXTERN_C_END }
#else
#define SEGUE_EXTERN_C_BEGIN
#define SEGUE_EXTERN_C_END
#endif

#endif /* SEGUE_ABI_MACROS_H */
