/* mps2-an386 (Cortex-M4F): QEMU maps 4 MiB each; we declare a real ECU-class part's sizes. */
MEMORY
{
  FLASH : ORIGIN = 0x00000000, LENGTH = 512K
  RAM   : ORIGIN = 0x20000000, LENGTH = 128K
}
