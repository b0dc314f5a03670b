/* A stand-in for Windows' bcryptprimitives.dll, for tests under wine only.
 *
 * Rust's standard library on Windows takes its random numbers from
 * ProcessPrng in bcryptprimitives.dll, which Windows 10 and later have and
 * Debian 12's wine 8 lacks, so wine cannot load a Rust DLL without it.
 * This one, placed beside the test host, gives ProcessPrng from
 * RtlGenRandom (advapi32's SystemFunction036), which wine has. It is never
 * shipped in an FMU. */

#include <windows.h>

BOOLEAN WINAPI SystemFunction036(PVOID buffer, ULONG length);

__declspec(dllexport) BOOL WINAPI ProcessPrng(PBYTE data, SIZE_T length) {
    while (length > 0) {
        ULONG chunk = length > 0x7fffffff ? 0x7fffffff : (ULONG)length;
        if (!SystemFunction036(data, chunk)) return FALSE;
        data += chunk;
        length -= chunk;
    }
    return TRUE;
}
