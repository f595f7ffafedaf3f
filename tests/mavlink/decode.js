// The independent decoder of tests/mavlink: node-mavlink (npm, pinned by package-lock.json) splits
// a byte stream (a file of concatenated frames, argv[2]) into MAVLink packets, checks each CRC
// with mavlink-mappings' own CRC_EXTRA table, and decodes the payloads with its own field layout.
// One line per packet: `name=... seq=... sysid=... compid=... len=...` then `field=value` with
// arrays as field[i]; last, a line `summary valid=.. invalid=.. unknown=.. crc_errors=..`.
'use strict'
const { readFileSync } = require('node:fs')
const { PassThrough } = require('node:stream')
const { MavLinkPacketSplitter, MavLinkPacketParser, minimal, common } = require('node-mavlink')

const registry = { ...minimal.REGISTRY, ...common.REGISTRY }
const bytes = readFileSync(process.argv[2])
let crcErrors = 0
const splitter = new MavLinkPacketSplitter({}, { onCrcError: () => { crcErrors++ } })
const parser = new MavLinkPacketParser()
const lines = []
parser.on('data', packet => {
  const h = packet.header
  const clazz = registry[h.msgid]
  if (!clazz) { lines.push(`name=UNKNOWN msgid=${h.msgid}`); return }
  const data = packet.protocol.data(packet.payload, clazz)
  const parts = [`name=${clazz.MSG_NAME}`, `magic=${h.magic}`, `seq=${h.seq}`, `sysid=${h.sysid}`,
                 `compid=${h.compid}`, `len=${h.payloadLength}`]
  for (const field of clazz.FIELDS) {
    const value = data[field.name]
    if (Array.isArray(value)) value.forEach((v, i) => parts.push(`${field.source}[${i}]=${v}`))
    else parts.push(`${field.source}=${value}`)
  }
  lines.push(parts.join(' '))
})
parser.on('end', () => {
  lines.push(`summary valid=${splitter.validPackages} invalid=${splitter.invalidPackages} ` +
             `unknown=${splitter.unknownPackagesCount} crc_errors=${crcErrors}`)
  process.stdout.write(lines.join('\n') + '\n')
})
const input = new PassThrough()
input.pipe(splitter).pipe(parser)
input.end(bytes)
