/* m7.ld — memory map of the bare-metal Cortex-M7 image (docs/m7-image.md).
 * FLASH: code + read-only data + the .data load image, at 0x00000000 — where qemu-system-arm -M mps2-an500
 *        loads it (its 4 MB SSRAM1 at 0x0, the Cortex-M7's reset VTOR). On an STM32H7 the internal flash is at
 *        0x08000000: change FLASH's ORIGIN (and nothing else) for that part.
 * RAM:   .data, .bss, the stack, at 0x20000000 — the MPS2's SSRAM2/3 and an STM32H7's 128 KB DTCM alike.
 * LENGTHs are the image budget (256 KiB flash, 128 KiB RAM): the link fails if the image outgrows them, and
 * the m7_image_size test reports the margin. No heap: no .heap section, no end/_end symbol for _sbrk.
 */
ENTRY(Reset_Handler)

MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 256K
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 128K
}

/* Stack: the top of RAM downwards; at least this much must stay free below it (ASSERT at the end).
 * 32 KiB: the replay measures its high-water mark (stack painting) and fails above it; docs/m7-image.md. */
__stack_size = 32K;

SECTIONS
{
  .isr_vector : ALIGN(128)
  {
    KEEP(*(.isr_vector))
  } > FLASH

  .text :
  {
    *(.text .text.*)
    *(.glue_7) *(.glue_7t) *(.vfp11_veneer) *(.v4_bx)
    KEEP(*(.init)) KEEP(*(.fini))
  } > FLASH

  .rodata : ALIGN(8)
  {
    *(.rodata .rodata.*)
  } > FLASH

  .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } > FLASH
  .ARM.exidx :
  {
    __exidx_start = .;
    *(.ARM.exidx* .gnu.linkonce.armexidx.*)
    __exidx_end = .;
  } > FLASH

  .preinit_array : ALIGN(4)
  {
    PROVIDE_HIDDEN(__preinit_array_start = .);
    KEEP(*(.preinit_array))
    PROVIDE_HIDDEN(__preinit_array_end = .);
  } > FLASH
  .init_array : ALIGN(4)
  {
    PROVIDE_HIDDEN(__init_array_start = .);
    KEEP(*(SORT(.init_array.*)))
    KEEP(*(.init_array))
    PROVIDE_HIDDEN(__init_array_end = .);
  } > FLASH
  .fini_array : ALIGN(4)
  {
    PROVIDE_HIDDEN(__fini_array_start = .);
    KEEP(*(SORT(.fini_array.*)))
    KEEP(*(.fini_array))
    PROVIDE_HIDDEN(__fini_array_end = .);
  } > FLASH

  .data : ALIGN(8)
  {
    __data_start = .;
    *(.data .data.*)
    . = ALIGN(8);
    __data_end = .;
  } > RAM AT > FLASH
  __data_load = LOADADDR(.data);

  .bss (NOLOAD) : ALIGN(8)
  {
    __bss_start = .;
    *(.bss .bss.*)
    *(COMMON)
    . = ALIGN(8);
    __bss_end = .;
  } > RAM

  __stack_top = ORIGIN(RAM) + LENGTH(RAM);
  __stack_limit = __stack_top - __stack_size;
  ASSERT(__bss_end <= __stack_limit, "m7.ld: .data + .bss leave less than __stack_size of RAM for the stack")

  /DISCARD/ : { *(.note.GNU-stack) *(.gnu_debuglink) *(.gnu.lto_*) }
}
