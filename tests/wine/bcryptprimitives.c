/* bcryptprimitives.dll for wine < 8.13, in the wine prefix of scripts/cross-hosts only (never
 * in an FMU): the one function Rust's std imports from it, ProcessPrng (Windows 10 and later;
 * "always returns TRUE"), over advapi32's RtlGenRandom (exported as SystemFunction036), which
 * every wine has. Both fill the buffer with cryptographically random bytes. */
#include <windows.h>

BOOLEAN WINAPI SystemFunction036(PVOID buffer, ULONG length);

__declspec(dllexport) BOOL WINAPI ProcessPrng(PBYTE data, SIZE_T length)
{
    while (length > 0) {
        ULONG chunk = length > 0x40000000u ? 0x40000000u : (ULONG)length;
        if (!SystemFunction036(data, chunk))
            return FALSE;
        data += chunk;
        length -= chunk;
    }
    return TRUE;
}
